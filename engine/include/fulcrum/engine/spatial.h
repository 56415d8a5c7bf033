// Spatial algebra in Featherstone's notation (RBDA, ch. 2), stored compactly.
//
// Conventions (see docs/conventions.md):
//  * 6-vectors are [angular; linear]. Motion = [w; v], Force = [n; f].
//  * A Transform X = (R, p) is the pose of frame B in frame A: a point with
//    B coordinates x_B has A coordinates R x_B + p.
//  * Motion/Force vectors are "at" the origin of the frame they are expressed
//    in. act() maps B quantities to A, actInv() maps A quantities to B.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace fulcrum {

using Vec3 = Eigen::Vector3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Vec4 = Eigen::Vector4d;
using Mat3 = Eigen::Matrix3d;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Quat = Eigen::Quaterniond;
using VecX = Eigen::VectorXd;
using MatX = Eigen::MatrixXd;
using Mat6X = Eigen::Matrix<double, 6, Eigen::Dynamic>;

// [a]x, the matrix of the cross product a x (.)
inline Mat3 skew(const Vec3& a) {
  Mat3 m;
  m << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return m;
}

// Spatial motion vector (twist) [w; v].
struct Motion {
  Vec6 m = Vec6::Zero();
  Motion() = default;
  explicit Motion(const Vec6& x) : m(x) {}
  Motion(const Vec3& w, const Vec3& v) {
    m.head<3>() = w;
    m.tail<3>() = v;
  }
  auto ang() { return m.head<3>(); }
  auto lin() { return m.tail<3>(); }
  auto ang() const { return m.head<3>(); }
  auto lin() const { return m.tail<3>(); }
  static Motion Zero() { return Motion(); }
  Motion operator+(const Motion& o) const { return Motion(Vec6(m + o.m)); }
  Motion operator-(const Motion& o) const { return Motion(Vec6(m - o.m)); }
  Motion operator*(double s) const { return Motion(Vec6(m * s)); }
  Motion& operator+=(const Motion& o) { m += o.m; return *this; }
  Motion& operator-=(const Motion& o) { m -= o.m; return *this; }
};

// Spatial force vector (wrench) [n; f].
struct Force {
  Vec6 m = Vec6::Zero();
  Force() = default;
  explicit Force(const Vec6& x) : m(x) {}
  Force(const Vec3& n, const Vec3& f) {
    m.head<3>() = n;
    m.tail<3>() = f;
  }
  auto ang() { return m.head<3>(); }
  auto lin() { return m.tail<3>(); }
  auto ang() const { return m.head<3>(); }
  auto lin() const { return m.tail<3>(); }
  static Force Zero() { return Force(); }
  Force operator+(const Force& o) const { return Force(Vec6(m + o.m)); }
  Force operator-(const Force& o) const { return Force(Vec6(m - o.m)); }
  Force operator*(double s) const { return Force(Vec6(m * s)); }
  Force& operator+=(const Force& o) { m += o.m; return *this; }
  Force& operator-=(const Force& o) { m -= o.m; return *this; }
};

// Power (scalar product of a force and a motion).
inline double dot(const Force& f, const Motion& v) { return f.m.dot(v.m); }

// Motion cross motion:  v x m  (RBDA eq. 2.31, crm).
inline Motion cross(const Motion& v, const Motion& x) {
  const Vec3 w = v.ang(), vl = v.lin(), xw = x.ang(), xv = x.lin();
  return Motion(w.cross(xw), w.cross(xv) + vl.cross(xw));
}

// Motion cross force:  v x* f  (RBDA eq. 2.32, crf).
inline Force cross(const Motion& v, const Force& f) {
  const Vec3 w = v.ang(), vl = v.lin(), n = f.ang(), fl = f.lin();
  return Force(w.cross(n) + vl.cross(fl), w.cross(fl));
}

// Rigid transform (R, p): pose of frame B in frame A.
struct Transform {
  Mat3 R = Mat3::Identity();
  Vec3 p = Vec3::Zero();
  Transform() = default;
  Transform(const Mat3& r, const Vec3& t) : R(r), p(t) {}
  static Transform Identity() { return Transform(); }

  // Composition: (this = A_X_B) * (o = B_X_C) = A_X_C.
  Transform operator*(const Transform& o) const { return Transform(R * o.R, R * o.p + p); }
  Transform inverse() const { return Transform(R.transpose(), -(R.transpose() * p)); }

  Vec3 actPoint(const Vec3& x) const { return R * x + p; }
  Vec3 actInvPoint(const Vec3& x) const { return R.transpose() * (x - p); }

  Motion act(const Motion& x) const {
    const Vec3 w = R * x.ang();
    return Motion(w, R * x.lin() + p.cross(w));
  }
  Motion actInv(const Motion& x) const {
    const Vec3 w = x.ang();
    return Motion(R.transpose() * w, R.transpose() * (x.lin() - p.cross(w)));
  }
  Force act(const Force& x) const {
    const Vec3 f = R * x.lin();
    return Force(R * x.ang() + p.cross(f), f);
  }
  Force actInv(const Force& x) const {
    const Vec3 f = x.lin();
    return Force(R.transpose() * (x.ang() - p.cross(f)), R.transpose() * f);
  }
  // The 6x6 motion transform (A_X_B as a Plücker matrix).
  Mat6 toMotionMatrix() const {
    Mat6 X;
    X.topLeftCorner<3, 3>() = R;
    X.topRightCorner<3, 3>().setZero();
    X.bottomLeftCorner<3, 3>() = skew(p) * R;
    X.bottomRightCorner<3, 3>() = R;
    return X;
  }
};

// Rotation about a unit axis (Rodrigues).
// s = sin(angle), c = cos(angle).
inline Mat3 axisAngle(const Vec3& axis, double s, double c) {
  const double t = 1.0 - c;
  const double x = axis.x(), y = axis.y(), z = axis.z();
  Mat3 R;
  R << t * x * x + c, t * x * y - s * z, t * x * z + s * y,
       t * x * y + s * z, t * y * y + c, t * y * z - s * x,
       t * x * z - s * y, t * y * z + s * x, t * z * z + c;
  return R;
}

// Rigid-body inertia about the body origin, from mass m, centre of mass c and
// rotational inertia Ic about the centre of mass (all in body coordinates).
struct Inertia {
  double m = 0.0;
  Vec3 c = Vec3::Zero();
  Mat3 Ic = Mat3::Zero();
  Inertia() = default;
  Inertia(double mass, const Vec3& com, const Mat3& Icom) : m(mass), c(com), Ic(Icom) {}
  static Inertia Zero() { return Inertia(); }

  // h = I v.
  Force operator*(const Motion& v) const {
    const Vec3 f = m * (v.lin() - c.cross(v.ang()));
    return Force(Ic * v.ang() + c.cross(f), f);
  }
  // Sum of two rigid bodies expressed in the same frame (exact, RBDA eq. 2.63).
  Inertia operator+(const Inertia& o) const {
    const double mt = m + o.m;
    if (mt <= 0.0) return Inertia(0.0, Vec3::Zero(), Ic + o.Ic);
    const Vec3 ct = (m * c + o.m * o.c) / mt;
    const Vec3 d1 = c - ct, d2 = o.c - ct;
    const Mat3 S1 = skew(d1), S2 = skew(d2);
    return Inertia(mt, ct, Ic + o.Ic - m * S1 * S1 - o.m * S2 * S2);
  }
  // Inertia of the same body seen in frame A, given X = A_X_B (this is in B).
  Inertia transformed(const Transform& X) const {
    return Inertia(m, X.actPoint(c), X.R * Ic * X.R.transpose());
  }
  // Rotational inertia about the frame origin.
  Mat3 aboutOrigin() const {
    const Mat3 S = skew(c);
    return Ic - m * S * S;
  }
  // The dense symmetric 6x6 matrix [[Io, m[c]x], [m[c]x^T, m 1]].
  Mat6 matrix() const {
    Mat6 M;
    const Mat3 S = skew(c);
    M.topLeftCorner<3, 3>() = Ic - m * S * S;
    M.topRightCorner<3, 3>() = m * S;
    M.bottomLeftCorner<3, 3>() = -m * S;
    M.bottomRightCorner<3, 3>() = m * Mat3::Identity();
    return M;
  }
  double kineticEnergy(const Motion& v) const { return 0.5 * dot((*this) * v, v); }
};

// A rigid-body (or composite) inertia about a point, compact: mass m, first
// moment h = m c (c: centre of mass from the point) and the rotational inertia
// Io about the point (symmetric). Sums of bodies about the same point are plain
// sums; I v costs 24 multiplications instead of the 6x6 product's 36.
struct SpatialInertia {
  double m = 0.0;
  Vec3 h = Vec3::Zero();
  Mat3 Io = Mat3::Zero();
  SpatialInertia& operator+=(const SpatialInertia& o) {
    m += o.m;
    h += o.h;
    Io += o.Io;
    return *this;
  }
  // [n; f] = [Io w + h x v; m v - h x w].
  Force operator*(const Motion& x) const {
    const Vec3 w = x.ang(), v = x.lin();
    Force f;
    f.m.head<3>().noalias() = Io * w;
    f.m.head<3>() += h.cross(v);
    f.m.tail<3>() = m * v - h.cross(w);
    return f;
  }
  // The dense matrix [[Io, [h]x], [[h]x^T, m 1]].
  Mat6 matrix() const {
    Mat6 M;
    writeMatrix(M);
    return M;
  }
  void writeMatrix(Mat6& M) const {
    M.topLeftCorner<3, 3>() = Io;
    M(0, 3) = 0.0;     M(0, 4) = -h.z(); M(0, 5) = h.y();
    M(1, 3) = h.z();   M(1, 4) = 0.0;    M(1, 5) = -h.x();
    M(2, 3) = -h.y();  M(2, 4) = h.x();  M(2, 5) = 0.0;
    M.bottomLeftCorner<3, 3>() = M.topRightCorner<3, 3>().transpose();
    M.bottomRightCorner<3, 3>().setZero();
    M(3, 3) = M(4, 4) = M(5, 5) = m;
  }
};

inline Force operator*(const Mat6& I, const Motion& v) { return Force(Vec6(I * v.m)); }

}  // namespace fulcrum
