// The forward-pass steps shared by the algorithms (internal header).
//
// Where the spatial quantities are taken. Every algorithm that works in world
// axes takes its spatial vectors about data.origin, the world position of body
// 0's frame in this call (the free-flyer's position for a floating robot), not
// about the world origin: positions enter only as differences from a point on
// the robot (data.ri), so the results do not depend on where the robot is in
// the world (no |p| x w cancellation 10 km away). data.oMi still holds world
// poses: oMi[i].p = origin + ri[i].
//
// For body i, given the parent's pose and velocity already in data:
//   R_i = R_parent Xtree.R XJ(q).R,  ri = r_parent + R_parent Xtree.p (+ prismatic offset),
//   S in world axes about the origin: [w; ri x w],  v = vparent + S qd.
// Gravity is handled by the algorithms (fictitious base acceleration -g).
#pragma once

#include <cmath>

#include "fulcrum/engine/data.h"
#include "fulcrum/engine/model.h"
#include "fulcrum/engine/sincos.h"

// The per-body steps are inlined into each algorithm's loop (the compiler would
// otherwise call them: they are large), so the loop keeps the model's arrays
// in registers across the steps.
#if defined(__GNUC__)
#define FULCRUM_STEP inline __attribute__((always_inline))
#else
#define FULCRUM_STEP inline
#endif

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
      double s, c;
      sinCos(qi, s, c);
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
    case JointType::Fixed:
      X = Xt;
      break;
  }
  return X;
}

inline bool isRevolute(JointType t) { return t == JointType::Revolute || t == JointType::Continuous; }

// World rotation oMi[i].R, position ri[i] relative to data.origin (and the
// world oMi[i].p), world motion subspace S of body i (parent already done).
// Body 0 sets data.origin.
FULCRUM_STEP void poseStep(const Model& m, Data& d, int i, const VecX& q) {
  const int p = m.parent[i];
  Transform& O = d.oMi[i];
  Vec3& r = d.ri[i];
  const int k = m.axis_index[i];
  const JointType jt = m.jtype[i];
  if (p >= 0) {
    const Transform& P = d.oMi[p];
    const Transform& Xt = m.Xtree[i];
    if (isRevolute(jt) && k >= 0) {
      // oMi.R = (oMp.R Xtree.R) Rot(e_k, q): two columns mix.
      const double qi = q[m.q_idx[i]];
      double s, c;
      sinCos(qi, s, c);
      if (m.xtree_rot_identity[i]) {
        rotateColumns(P.R, k, m.axis_sign[i] * s, c, O.R);
      } else {
        Mat3 A;
        A.noalias() = P.R * Xt.R;
        rotateColumns(A, k, m.axis_sign[i] * s, c, O.R);
      }
      r.noalias() = P.R * Xt.p;
    } else {
      const Transform X = localPose(m, i, q);
      O.R.noalias() = P.R * X.R;
      r.noalias() = P.R * X.p;
    }
    r += d.ri[p];
  } else {
    const Transform X = localPose(m, i, q);
    O.R = X.R;
    if (i == 0) {
      d.origin = X.p;
      r.setZero();
    } else {
      r = X.p - d.origin;  // a second root: its offset from body 0
    }
  }
  O.p = d.origin + r;
  switch (jt) {
    case JointType::Revolute:
    case JointType::Continuous: {
      const Vec3 w = k >= 0 ? Vec3(m.axis_sign[i] * O.R.col(k)) : Vec3(O.R * m.axis[i]);
      d.S[i].m.head<3>() = w;
      d.S[i].m.tail<3>() = r.cross(w);
      break;
    }
    case JointType::Prismatic:
      d.S[i].m.head<3>().setZero();
      d.S[i].m.tail<3>().noalias() = O.R * m.axis[i];
      break;
    case JointType::Free:
      d.S0.setZero();
      d.S0.topLeftCorner<3, 3>() = O.R;
      d.S0.bottomRightCorner<3, 3>() = O.R;
      if (i != 0) d.S0.bottomLeftCorner<3, 3>().noalias() = skew(r) * O.R;
      break;
    case JointType::Fixed: break;
  }
}

// Spatial inertia of body i in world axes about data.origin (needs the pose).
FULCRUM_STEP void worldInertia(const Model& m, const Data& d, int i, SpatialInertia& Y) {
  const Inertia& Ib = m.inertia[i];
  const Mat3& R = d.oMi[i].R;
  Vec3 c;
  c.noalias() = R * Ib.c;
  c += d.ri[i];
  Y.m = Ib.m;
  Y.h = Ib.m * c;
  // R Ic R^T + m (|c|^2 1 - c c^T).
  Mat3 T;
  T.noalias() = R * Ib.Ic;
  Y.Io.noalias() = T * R.transpose();
  Y.Io.noalias() -= Y.h * c.transpose();
  Y.Io.diagonal().array() += Y.h.dot(c);
}

// Velocity of body i (world axes about the origin) and vJ = S qd.
FULCRUM_STEP void velocityStep(const Model& m, Data& d, int i, const VecX& v, Motion& vJ) {
  const int p = m.parent[i];
  if (m.jtype[i] == JointType::Free) {
    vJ.m.noalias() = d.S0 * v.segment<6>(m.v_idx[i]);
    d.v[i] = vJ;
  } else if (m.jtype[i] == JointType::Fixed) {
    vJ = Motion::Zero();
    d.v[i] = p < 0 ? Motion::Zero() : d.v[p];
  } else {
    vJ = d.S[i] * v[m.v_idx[i]];
    d.v[i] = p < 0 ? vJ : d.v[p] + vJ;
  }
}

// Momentum of body i about the origin, [L; P], from its mass, CoM and
// rotational inertia (no 6x6 matrix is formed). Adds m c to mc.
FULCRUM_STEP Force bodyMomentum(const Model& m, const Data& d, int i, Vec3& mc) {
  const Inertia& Ib = m.inertia[i];
  const Mat3& R = d.oMi[i].R;
  const Motion& V = d.v[i];
  Vec3 c;
  c.noalias() = R * Ib.c;
  c += d.ri[i];
  const Vec3 w = V.ang();
  const Vec3 P = Ib.m * (V.lin() + w.cross(c));
  Vec3 wb;
  wb.noalias() = R.transpose() * w;
  Vec3 Iw;
  Iw.noalias() = Ib.Ic * wb;
  Force h;
  h.m.head<3>().noalias() = R * Iw;
  h.m.head<3>() += c.cross(P);
  h.m.tail<3>() = P;
  mc += Ib.m * c;
  return h;
}

// The centroidal quantities from the sums about the origin (mc = sum m c with
// c relative to the origin; hO = total momentum about the origin).
inline void finishCentroidal(const Model& m, Data& d, const Vec3& mc, const Force& hO) {
  const Inertia& W = m.worldInertia();
  d.mass = m.totalMass();
  const Vec3 com = d.mass > 0.0 ? Vec3((mc + W.m * (W.c - d.origin)) / d.mass) : Vec3::Zero();
  d.rcom = com;
  d.com = d.origin + com;
  d.hO = hO;
  d.vcom = d.mass > 0.0 ? Vec3(hO.lin() / d.mass) : Vec3::Zero();
  d.hg = Force(hO.ang() - com.cross(hO.lin()), hO.lin());
}

inline void finishCom(const Model& m, Data& d, const Vec3& mc) {
  const Inertia& W = m.worldInertia();
  d.mass = m.totalMass();
  const Vec3 com = d.mass > 0.0 ? Vec3((mc + W.m * (W.c - d.origin)) / d.mass) : Vec3::Zero();
  d.rcom = com;
  d.com = d.origin + com;
}

// An external force on body i (world axes about the body origin) about the origin.
inline Force fextAboutOrigin(const Data& d, int i, const Force& f) {
  return Force(Vec3(f.ang() + d.ri[i].cross(f.lin())), f.lin());
}

// Position of a frame's origin relative to data.origin (world axes), along
// the tree: ri of its body plus the rotated placement (no world subtraction).
inline Vec3 frameOffset(const Model& m, const Data& d, int frame) {
  const Frame& F = m.frames[frame];
  if (F.body < 0) return Vec3(d.oMf[frame].p - d.origin);  // welded to the world: a world point
  Vec3 r;
  r.noalias() = d.oMi[F.body].R * F.placement.p;
  r += d.ri[F.body];
  return r;
}

// Poses and subtree composite inertias into d.Ycrb, and data.com (crba.cpp).
void compositeInertias(const Model& m, Data& d, const VecX& q);

inline Motion gravityMotion(const Model& m) { return Motion(Vec3::Zero(), m.gravity); }

}  // namespace fulcrum::detail
