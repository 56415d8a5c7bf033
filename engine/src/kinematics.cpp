#include "fulcrum/engine/kinematics.h"

#include "check.h"
#include "pass.h"

namespace fulcrum {

namespace {
// Sum of m c (c: CoM relative to the origin) for body i.
inline void addMassMoment(const Model& m, const Data& d, int i, Vec3& mc) {
  const Inertia& Ib = m.inertia[i];
  Vec3 c;
  c.noalias() = d.oMi[i].R * Ib.c;
  c += d.ri[i];
  mc += Ib.m * c;
}
}  // namespace

void forwardKinematics(const Model& m, Data& d, const VecX& q) {
  detail::checkData(m, d, "forwardKinematics");
  detail::checkQ(m, "forwardKinematics", q);
  Vec3 mc = Vec3::Zero();
  for (int i = 0; i < m.nb; ++i) {
    detail::poseStep(m, d, i, q);
    addMassMoment(m, d, i, mc);
  }
  detail::finishCom(m, d, mc);
}

void forwardKinematics(const Model& m, Data& d, const VecX& q, const VecX& v) {
  detail::checkData(m, d, "forwardKinematics");
  detail::checkQ(m, "forwardKinematics", q);
  detail::checkV(m, "forwardKinematics", "v", v);
  Vec3 mc = Vec3::Zero();
  Force hO;
  Motion vJ;
  for (int i = 0; i < m.nb; ++i) {
    detail::poseStep(m, d, i, q);
    detail::velocityStep(m, d, i, v, vJ);
    hO += detail::bodyMomentum(m, d, i, mc);
  }
  detail::finishCentroidal(m, d, mc, hO);
}

namespace detail {
// Measurement hook (bench/engine_hooks.h), not API: the poses and velocities
// of forwardKinematics(q, v) without each body's momentum and the CoM sums,
// the work of Pinocchio's forwardKinematics(q, v) (docs/performance.md).
void forwardKinematicsWithoutMomentum(const Model& m, Data& d, const VecX& q, const VecX& v) {
  Motion vJ;
  for (int i = 0; i < m.nb; ++i) {
    detail::poseStep(m, d, i, q);
    detail::velocityStep(m, d, i, v, vJ);
  }
}
}  // namespace detail

void forwardKinematics(const Model& m, Data& d, const VecX& q, const VecX& v, const VecX& a) {
  detail::checkData(m, d, "forwardKinematics");
  detail::checkQ(m, "forwardKinematics", q);
  detail::checkV(m, "forwardKinematics", "v", v);
  detail::checkV(m, "forwardKinematics", "a", a);
  Vec3 mc = Vec3::Zero();
  Force hO;
  Motion vJ;
  for (int i = 0; i < m.nb; ++i) {
    detail::poseStep(m, d, i, q);
    detail::velocityStep(m, d, i, v, vJ);
    hO += detail::bodyMomentum(m, d, i, mc);
    const int p = m.parent[i];
    if (m.jtype[i] == JointType::Free) {
      d.a[i].m.noalias() = d.S0 * a.segment<6>(m.v_idx[i]);
    } else {
      d.c[i] = cross(d.v[i], vJ);
      d.a[i] = d.S[i] * a[m.v_idx[i]] + d.c[i];
      if (p >= 0) d.a[i] += d.a[p];
    }
  }
  detail::finishCentroidal(m, d, mc, hO);
}

void updateFramePlacements(const Model& m, Data& d) {
  detail::checkData(m, d, "updateFramePlacements");
  const int nf = static_cast<int>(m.frames.size());
  for (int k = 0; k < nf; ++k) {
    const Frame& F = m.frames[k];
    if (F.body >= 0) d.oMf[k] = d.oMi[F.body] * F.placement;
  }
}

Motion frameVelocityWorldAligned(const Model& m, const Data& d, int frame) {
  detail::checkData(m, d, "frameVelocityWorldAligned");
  detail::checkFrame(m, "frameVelocityWorldAligned", frame);
  const int b = m.frames[frame].body;
  if (b < 0) return Motion::Zero();
  const Motion& V = d.v[b];
  const Vec3 w = V.ang();
  return Motion(w, V.lin() + w.cross(detail::frameOffset(m, d, frame)));
}

Motion frameAccelerationWorldAligned(const Model& m, const Data& d, int frame) {
  detail::checkData(m, d, "frameAccelerationWorldAligned");
  detail::checkFrame(m, "frameAccelerationWorldAligned", frame);
  const int b = m.frames[frame].body;
  if (b < 0) return Motion::Zero();
  const Vec3 p = detail::frameOffset(m, d, frame);
  const Vec3 w = d.v[b].ang();
  const Vec3 vp = d.v[b].lin() + w.cross(p);  // velocity of the point
  // Spatial acceleration at the origin -> classical acceleration of point p.
  const Vec3 dw = d.a[b].ang();
  return Motion(dw, d.a[b].lin() + dw.cross(p) + w.cross(vp));
}

void frameJacobian(const Model& m, Data& d, int frame) {
  detail::checkData(m, d, "frameJacobian");
  detail::checkFrame(m, "frameJacobian", frame);
  d.J.setZero();
  int b = m.frames[frame].body;
  const Vec3 p = detail::frameOffset(m, d, frame);
  while (b >= 0) {
    if (m.jtype[b] == JointType::Free) {
      for (int k = 0; k < 6; ++k) {
        const Vec6 s = d.S0.col(k);
        d.J.col(m.v_idx[b] + k) << s.head<3>(), s.tail<3>() + s.head<3>().cross(p);
      }
    } else {
      const Motion& s = d.S[b];
      d.J.col(m.v_idx[b]) << s.ang(), s.lin() + s.ang().cross(p);
    }
    b = m.parent[b];
  }
}

}  // namespace fulcrum
