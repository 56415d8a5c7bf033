// Centre of mass, energies and centroidal momentum (world axes).
//
// The forward passes of forwardKinematics(q, v), rnea and aba already fill
// data.com, data.vcom, data.hO and data.hg in-pass (paper eqs. 13-14), each in
// its own way (forwardKinematics: each body's m, CoM and rotational inertia;
// aba: the world spatial inertia; rnea: subtree sums in body coordinates).
#pragma once

#include "fulcrum/engine/data.h"
#include "fulcrum/engine/model.h"

namespace fulcrum {

// Writes data.com (world-welded links included). Runs forwardKinematics(q).
const Vec3& centerOfMass(const Model& model, Data& data, const VecX& q);

// Eq. 13 summed link by link (one forward pass, forwardKinematics(q, v)):
// writes data.com, data.vcom, data.hO and data.hg, where
// hg = [angular momentum about the CoM; linear momentum].
const Force& computeCentroidalMomentum(const Model& model, Data& data, const VecX& q, const VecX& v);

// Angular momentum about a world point, from data.hO (after any routine that fills it).
inline Vec3 angularMomentumAbout(const Data& data, const Vec3& point) {
  return data.hO.ang() - (point - data.origin).cross(data.hO.lin());
}

// Centroidal momentum matrix Ag (6 x nv): hg = Ag v. Writes data.Ag (runs crba's
// first passes; data.M is left untouched).
const Mat6X& centroidalMomentumMatrix(const Model& model, Data& data, const VecX& q);

// 1/2 v^T (M + diag(armature)) v. Runs forwardKinematics(q, v).
double kineticEnergy(const Model& model, Data& data, const VecX& q, const VecX& v);

// -m g . r_G (zero at the world origin). Runs forwardKinematics(q).
double potentialEnergy(const Model& model, Data& data, const VecX& q);

}  // namespace fulcrum
