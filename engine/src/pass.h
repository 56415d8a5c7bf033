// The forward-pass step shared by every algorithm (internal header).
//
// For body i, given the parent's pose and velocity already in data:
//   oMi = oMparent * Xtree * XJ(q),  S in world,  oI = world inertia,
//   v = vparent + S qd,  c = v x (S qd),  h = oI v.
// Gravity is handled by the algorithms (fictitious base acceleration -g).
#pragma once

#include <cmath>

#include "fulcrum/engine/data.h"
#include "fulcrum/engine/model.h"

namespace fulcrum::detail {

// a x e_k.
inline Vec3 crossAxis(const Vec3& a, int k) {
  switch (k) {
    case 0: return Vec3(0.0, a.z(), -a.y());
    case 1: return Vec3(-a.z(), 0.0, a.x());
    default: return Vec3(a.y(), -a.x(), 0.0);
  }
}

// out = A * Rot(e_k, angle), given s = sin(angle), c = cos(angle): only two
// columns mix (12 multiplications instead of a 3x3 product).
inline void rotateColumns(const Mat3& A, int k, double s, double c, Mat3& out) {
  const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
  out.col(k) = A.col(k);
  out.col(k1) = c * A.col(k1) + s * A.col(k2);
  out.col(k2) = c * A.col(k2) - s * A.col(k1);
}

// Pose of body i in its parent body frame: Xtree * XJ(q).
inline Transform localPose(const Model& m, int i, const VecX& q) {
  const Transform& Xt = m.Xtree[i];
  Transform X;
  switch (m.jtype[i]) {
    case JointType::Revolute:
    case JointType::Continuous: {
      const double qi = q[m.q_idx[i]];
      const double s = std::sin(qi), c = std::cos(qi);
      const int k = m.axis_index[i];
      if (k >= 0) {
        rotateColumns(Xt.R, k, m.axis_sign[i] * s, c, X.R);
      } else {
        X.R.noalias() = Xt.R * axisAngle(m.axis[i], s, c);
      }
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
  return X;
}

// World pose oMi and world motion subspace S of body i (parent pose in data).
inline void poseStep(const Model& m, Data& d, int i, const VecX& q) {
  const int p = m.parent[i];
  Transform& O = d.oMi[i];
  const int k = m.axis_index[i];
  const bool revolute = m.jtype[i] == JointType::Revolute || m.jtype[i] == JointType::Continuous;
  if (revolute && k >= 0 && p >= 0) {
    // Fast path: oMi.R = (oMp.R Xtree.R) Rot(e_k, q).
    const Transform& P = d.oMi[p];
    const Transform& Xt = m.Xtree[i];
    const double qi = q[m.q_idx[i]];
    const double s = std::sin(qi), c = std::cos(qi);
    if (m.xtree_rot_identity[i]) {
      rotateColumns(P.R, k, m.axis_sign[i] * s, c, O.R);
    } else {
      Mat3 A;
      A.noalias() = P.R * Xt.R;
      rotateColumns(A, k, m.axis_sign[i] * s, c, O.R);
    }
    O.p.noalias() = P.R * Xt.p;
    O.p += P.p;
  } else {
    const Transform X = localPose(m, i, q);
    if (p < 0) {
      O = X;
    } else {
      const Transform& P = d.oMi[p];
      O.R.noalias() = P.R * X.R;
      O.p.noalias() = P.R * X.p;
      O.p += P.p;
    }
  }
  switch (m.jtype[i]) {
    case JointType::Revolute:
    case JointType::Continuous: {
      const Vec3 w = k >= 0 ? Vec3(m.axis_sign[i] * O.R.col(k)) : Vec3(O.R * m.axis[i]);
      d.S[i].m.head<3>() = w;
      d.S[i].m.tail<3>() = O.p.cross(w);
      break;
    }
    case JointType::Prismatic:
      d.S[i].m.head<3>().setZero();
      d.S[i].m.tail<3>().noalias() = O.R * m.axis[i];
      break;
    case JointType::Free: d.S0 = O.toMotionMatrix(); break;
    case JointType::Fixed: break;
  }
}

// World spatial inertia of body i (needs oMi[i]). Returns the world CoM times mass.
inline Vec3 inertiaStep(const Model& m, Data& d, int i) {
  const Inertia& Ib = m.inertia[i];
  const Transform& O = d.oMi[i];
  const Vec3 c = O.actPoint(Ib.c);
  const double mass = Ib.m;
  const Vec3 mc = mass * c;
  Mat3 T;
  T.noalias() = O.R * Ib.Ic;
  Mat6& I = d.oI[i];
  // Rotational inertia about the world origin: R Ic R^T + m (|c|^2 1 - c c^T).
  I.topLeftCorner<3, 3>().noalias() = T * O.R.transpose();
  I.topLeftCorner<3, 3>().noalias() -= mc * c.transpose();
  I.topLeftCorner<3, 3>().diagonal().array() += mc.dot(c);
  // m [c]x and its transpose.
  I(0, 3) = 0.0;     I(0, 4) = -mc.z(); I(0, 5) = mc.y();
  I(1, 3) = mc.z();  I(1, 4) = 0.0;     I(1, 5) = -mc.x();
  I(2, 3) = -mc.y(); I(2, 4) = mc.x();  I(2, 5) = 0.0;
  I.bottomLeftCorner<3, 3>() = I.topRightCorner<3, 3>().transpose();
  I.bottomRightCorner<3, 3>().setZero();
  I(3, 3) = I(4, 4) = I(5, 5) = mass;
  return mc;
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
  const Inertia& W = m.worldInertia();
  d.mass = m.totalMass();
  d.com = d.mass > 0.0 ? Vec3((mc + W.m * W.c) / d.mass) : Vec3::Zero();
  d.hO = hO;
  d.vcom = d.mass > 0.0 ? Vec3(hO.lin() / d.mass) : Vec3::Zero();
  d.hg = Force(hO.ang() - d.com.cross(hO.lin()), hO.lin());
}

inline void finishCom(const Model& m, Data& d, const Vec3& mc) {
  const Inertia& W = m.worldInertia();
  d.mass = m.totalMass();
  d.com = d.mass > 0.0 ? Vec3((mc + W.m * W.c) / d.mass) : Vec3::Zero();
}

inline Motion gravityMotion(const Model& m) { return Motion(Vec3::Zero(), m.gravity); }

}  // namespace fulcrum::detail
