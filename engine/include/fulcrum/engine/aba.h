// Articulated-body algorithm (RBDA §7.3, floating base §9.4) in world axes,
// about data.origin (body 0's origin, data.h).
//
//   (M(q) + diag(armature)) qdd = tau - damping .* v - C(q, v) v - g(q) + J^T fext
//
// fext (optional): one spatial force per body, world axes about that body's
// origin (rnea.h, forceAtOffset). For a floating base, tau[0:6] is ignored (the free-flyer is passive);
// ddq[0:6] is the derivative of the root-frame base velocity [w_B; v_B].
// Writes data.ddq, data.a (true accelerations), the kinematics of
// forwardKinematics(q, v) and the in-pass centroidal quantities.
#pragma once

#include <vector>

#include "fulcrum/engine/data.h"
#include "fulcrum/engine/model.h"

namespace fulcrum {

const VecX& aba(const Model& model, Data& data, const VecX& q, const VecX& v, const VecX& tau,
                const std::vector<Force>* fext = nullptr);

// ABA reusing the kinematics of a preceding forwardKinematics(model, data, q, v)
// (poses, S, v, c, world inertias and momenta): passes 2 and 3 only. Lets a
// simulator compute contact forces from the kinematics first with no second
// traversal. Same result as aba(q, v, tau, fext), bit for bit.
const VecX& abaWithKinematics(const Model& model, Data& data, const VecX& v, const VecX& tau,
                              const std::vector<Force>* fext = nullptr);

}  // namespace fulcrum
