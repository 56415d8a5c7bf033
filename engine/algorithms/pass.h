// The forward-pass step shared by every algorithm (internal header).
//
// For body i, given the parent's pose and velocity already in data:
//   oMi = oMparent * Xtree * XJ(q),  S in world,  oI = world inertia,
//   v = vparent + S qd,  c = v x (S qd),  h = oI v.
// Gravity is handled by the algorithms (fictitious base acceleration -g).
#pragma once

#include <cmath>

#include "engine/model/data.h"
#include "engine/model/model.h"

namespace fulcrum::detail {

// Joint placement and world pose only (no velocity).
inline void poseStep(const Model& m, Data& d, int i, const VecX& q) {
  const int p = m.parent[i];
  const Transform& Xt = m.Xtree[i];
  Transform X;  // body pose in the parent body frame
  switch (m.jtype[i]) {
    case JointType::Revolute:
    case JointType::Continuous: {
      const double qi = q[m.q_idx[i]];
      X.R.noalias() = Xt.R * axisAngle(m.axis[i], std::sin(qi), std::cos(qi));
      X.p = Xt.p;
      break;
    }
    case JointType::Prismatic:
      X.R = Xt.R;
      X.p = Xt.p + Xt.R * (m.axis[i] * q[m.q_idx[i]]);
      break;
    case JointType::Free: {
      const int k = m.q_idx[i];
      Quat Q(q[k + 3], q[k + 4], q[k + 5], q[k + 6]);
      Q.normalize();
      X.R = Q.toRotationMatrix();
      X.p = Vec3(q[k], q[k + 1], q[k + 2]);
      break;
    }
    case JointType::Fixed: break;
  }
  if (p < 0) {
    d.oMi[i] = X;
  } else {
    const Transform& P = d.oMi[p];
    d.oMi[i].R.noalias() = P.R * X.R;
    d.oMi[i].p.noalias() = P.R * X.p;
    d.oMi[i].p += P.p;
  }
  const Transform& O = d.oMi[i];
  switch (m.jtype[i]) {
    case JointType::Revolute:
    case JointType::Continuous: {
      const Vec3 w = O.R * m.axis[i];
      d.S[i] = Motion(w, O.p.cross(w));
      break;
    }
    case JointType::Prismatic: d.S[i] = Motion(Vec3::Zero(), O.R * m.axis[i]); break;
    case JointType::Free: d.S0 = O.toMotionMatrix(); break;
    case JointType::Fixed: break;
  }
}

// World spatial inertia of body i (needs oMi[i]). Returns the world CoM times mass.
inline Vec3 inertiaStep(const Model& m, Data& d, int i) {
  const Inertia& Ib = m.inertia[i];
  const Transform& O = d.oMi[i];
  const Vec3 c = O.actPoint(Ib.c);
  Mat3 Ic;
  Ic.noalias() = O.R * Ib.Ic * O.R.transpose();
  const Mat3 C = skew(c);
  Mat6& I = d.oI[i];
  I.topLeftCorner<3, 3>().noalias() = Ic - Ib.m * C * C;
  I.topRightCorner<3, 3>() = Ib.m * C;
  I.bottomLeftCorner<3, 3>() = -Ib.m * C;
  I.bottomRightCorner<3, 3>() = Ib.m * Mat3::Identity();
  return Ib.m * c;
}

// Velocity, velocity-product acceleration and momentum of body i.
inline void velocityStep(const Model& m, Data& d, int i, const VecX& v) {
  const int p = m.parent[i];
  Motion vJ;
  if (m.jtype[i] == JointType::Free) {
    vJ.m.noalias() = d.S0 * v.segment<6>(m.v_idx[i]);
    d.v[i] = vJ;
    d.c[i] = Motion::Zero();  // d/dt (S0 v_local) = S0 a_local exactly
  } else {
    vJ = d.S[i] * v[m.v_idx[i]];
    d.v[i] = p < 0 ? vJ : d.v[p] + vJ;
    d.c[i] = cross(d.v[i], vJ);
  }
  d.h[i].m.noalias() = d.oI[i] * d.v[i].m;
}

// Accumulates the in-pass centroidal sums into data (call with the sums).
inline void finishCentroidal(const Model& m, Data& d, const Vec3& mc, const Force& hO) {
  const Inertia& W = m.world_inertia;
  d.mass = m.total_mass;
  d.com = d.mass > 0.0 ? Vec3((mc + W.m * W.c) / d.mass) : Vec3::Zero();
  d.hO = hO;
  d.vcom = d.mass > 0.0 ? Vec3(hO.lin() / d.mass) : Vec3::Zero();
  d.hg = Force(hO.ang() - d.com.cross(hO.lin()), hO.lin());
}

inline void finishCom(const Model& m, Data& d, const Vec3& mc) {
  const Inertia& W = m.world_inertia;
  d.mass = m.total_mass;
  d.com = d.mass > 0.0 ? Vec3((mc + W.m * W.c) / d.mass) : Vec3::Zero();
}

inline Motion gravityMotion(const Model& m) { return Motion(Vec3::Zero(), m.gravity); }

}  // namespace fulcrum::detail
