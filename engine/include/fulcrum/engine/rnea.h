// Recursive Newton-Euler inverse dynamics (RBDA §5.3), in world coordinates.
//
//   tau = M(q) a + C(q, v) v + g(q) - J^T fext + armature .* a + damping .* v
//
// fext (optional) holds one spatial force per body, world axes about that
// body's origin oMi[i].p (see forceAtOffset). For a floating base, tau[0:6] is the
// wrench the free-flyer would need, expressed in the root frame (zero when a
// is the true acceleration).
// Works in body coordinates (constant body inertias). Writes: data.tau,
// data.liMi, data.vl, data.al, data.f (body coordinates), data.hs, data.mcs,
// and the in-pass centroidal quantities data.com (and, with v, data.vcom,
// data.hO, data.hg). data.oMi is written only when fext is given.
#pragma once

#include <vector>

#include "fulcrum/engine/data.h"
#include "fulcrum/engine/model.h"

namespace fulcrum {

// A force `f` and couple `n` (world axes) applied at the point `offset` from a
// body's origin (offset = point - oMi[body].p, world axes), as that body's fext
// entry (world axes about its origin).
inline Force forceAtOffset(const Vec3& offset, const Vec3& f, const Vec3& n = Vec3::Zero()) {
  return Force(n + offset.cross(f), f);
}

// The same for a force at a world point, given the kinematics in data (after
// forwardKinematics): the lever is formed as (point - data.origin) - data.ri[body],
// so it keeps its digits far from the world origin.
inline Force forceAtWorldPoint(const Data& data, int body, const Vec3& point, const Vec3& f,
                               const Vec3& n = Vec3::Zero()) {
  return forceAtOffset(Vec3((point - data.origin) - data.ri[static_cast<std::size_t>(body)]), f, n);
}

const VecX& rnea(const Model& model, Data& data, const VecX& q, const VecX& v, const VecX& a,
                 const std::vector<Force>* fext = nullptr);

// C(q, v) v + g(q) + damping .* v  (rnea with a = 0). Writes data.tau.
const VecX& nonLinearEffects(const Model& model, Data& data, const VecX& q, const VecX& v);

// g(q) (rnea with v = a = 0). Writes data.tau.
const VecX& generalizedGravity(const Model& model, Data& data, const VecX& q);

}  // namespace fulcrum
