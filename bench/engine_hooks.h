// Internal entry points of the engine, exported for the benchmarks only (not
// API; they may change or go): the algorithms without their in-pass
// centroidal work, so that what that work costs can be measured
// (docs/performance.md, "What bounds each algorithm").
#pragma once

#include "fulcrum/engine/engine.h"

namespace fulcrum::detail {
// rnea(q, v, a) without the subtree momentum and mass-moment sums (data.com,
// data.hg are not written).
const VecX& rneaWithoutCentroidal(const Model& m, Data& d, const VecX& q, const VecX& v, const VecX& a);
// forwardKinematics(q, v) without each body's momentum and the CoM: poses
// (data.oMi, data.ri), motion subspaces and velocities only.
void forwardKinematicsWithoutMomentum(const Model& m, Data& d, const VecX& q, const VecX& v);
}  // namespace fulcrum::detail
