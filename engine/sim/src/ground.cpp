#include "fulcrum/sim/ground.h"

#include <cmath>
#include <stdexcept>

namespace fulcrum::sim {

Mat3 rpyToMatrix(const Vec3& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Vec3::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Vec3::UnitX()))
      .toRotationMatrix();
}

TiltingGround::TiltingGround(const Vec3& axis, const Vec3& pivot, double amplitude_rad, double frequency_hz,
                             double phase_rad, const Transform& base)
    : axis_(axis.normalized()), pivot_(pivot), amp_(amplitude_rad), freq_(frequency_hz), phase_(phase_rad), base_(base) {
  if (!(axis.norm() > 0.0) || !axis.allFinite()) throw std::invalid_argument("tilting ground: axis must be non-zero");
  if (!std::isfinite(amplitude_rad) || !std::isfinite(frequency_hz) || frequency_hz < 0.0)
    throw std::invalid_argument("tilting ground: amplitude and frequency must be finite, frequency >= 0");
}

double TiltingGround::angle(double t) const { return amp_ * std::sin(2.0 * M_PI * freq_ * t + phase_); }

void TiltingGround::evaluate(double t, Transform& X_WG, Motion& v_WG) const {
  const double w = 2.0 * M_PI * freq_;
  const double th = amp_ * std::sin(w * t + phase_);
  const double dth = amp_ * w * std::cos(w * t + phase_);
  const Mat3 R = axisAngle(axis_, std::sin(th), std::cos(th));
  // Rotation about the pivot: x -> R (x - pivot) + pivot, applied to the base
  // pose (the offset from the pivot is rotated, so a pivot 10 km away loses nothing).
  const Vec3 arm = R * (base_.p - pivot_);
  X_WG = Transform(R * base_.R, pivot_ + arm);
  // Angular velocity and the velocity of G's origin (a rotation about the pivot).
  const Vec3 omega = axis_ * dth;
  v_WG = Motion(omega, omega.cross(arm));
}

ScriptedGround::ScriptedGround(std::vector<Key> keys) : keys_(std::move(keys)) {
  if (keys_.empty()) throw std::invalid_argument("scripted ground: no keyframes");
  for (size_t i = 0; i < keys_.size(); ++i) {
    if (!std::isfinite(keys_[i].t) || !keys_[i].position.allFinite() || !keys_[i].rpy.allFinite())
      throw std::invalid_argument("scripted ground: keyframe " + std::to_string(i) + " is not finite");
    if (i > 0 && !(keys_[i].t > keys_[i - 1].t))
      throw std::invalid_argument("scripted ground: keyframe times must increase (keyframe " + std::to_string(i) + ")");
  }
}

void ScriptedGround::sample(double t, Vec3& p, Vec3& rpy, Vec3& dp, Vec3& drpy) const {
  const size_t n = keys_.size();
  dp.setZero();
  drpy.setZero();
  if (n == 1 || t <= keys_.front().t) {
    p = keys_.front().position;
    rpy = keys_.front().rpy;
    return;
  }
  if (t >= keys_.back().t) {
    p = keys_.back().position;
    rpy = keys_.back().rpy;
    return;
  }
  size_t i = 0;
  while (keys_[i + 1].t < t) ++i;
  const Key& a = keys_[i];
  const Key& b = keys_[i + 1];
  const double h = b.t - a.t;
  // Catmull-Rom tangents (zero at the ends, so the curve starts and stops at rest).
  auto tangent = [&](size_t k, auto get) -> Vec3 {
    if (k == 0 || k + 1 >= n) return Vec3::Zero();
    return (get(keys_[k + 1]) - get(keys_[k - 1])) / (keys_[k + 1].t - keys_[k - 1].t);
  };
  const double s = (t - a.t) / h;
  const double h00 = 2 * s * s * s - 3 * s * s + 1, h10 = s * s * s - 2 * s * s + s;
  const double h01 = -2 * s * s * s + 3 * s * s, h11 = s * s * s - s * s;
  const double d00 = (6 * s * s - 6 * s) / h, d10 = (3 * s * s - 4 * s + 1) / h;
  const double d01 = (-6 * s * s + 6 * s) / h, d11 = (3 * s * s - 2 * s) / h;
  auto pos = [](const Key& k) { return k.position; };
  auto ang = [](const Key& k) { return k.rpy; };
  const Vec3 ma = tangent(i, pos), mb = tangent(i + 1, pos);
  const Vec3 ra = tangent(i, ang), rb = tangent(i + 1, ang);
  p = h00 * a.position + h10 * h * ma + h01 * b.position + h11 * h * mb;
  dp = d00 * a.position + d10 * h * ma + d01 * b.position + d11 * h * mb;
  rpy = h00 * a.rpy + h10 * h * ra + h01 * b.rpy + h11 * h * rb;
  drpy = d00 * a.rpy + d10 * h * ra + d01 * b.rpy + d11 * h * rb;
}

void ScriptedGround::evaluate(double t, Transform& X_WG, Motion& v_WG) const {
  Vec3 p, rpy, dp, drpy;
  sample(t, p, rpy, dp, drpy);
  X_WG = Transform(rpyToMatrix(rpy), p);
  // Angular velocity from rpy rates: w = z dyaw + Rz ey dpitch + Rz Ry ex droll.
  const Mat3 Rz = Eigen::AngleAxisd(rpy.z(), Vec3::UnitZ()).toRotationMatrix();
  const Mat3 Ry = Eigen::AngleAxisd(rpy.y(), Vec3::UnitY()).toRotationMatrix();
  const Vec3 w = Vec3::UnitZ() * drpy.z() + Rz * Vec3::UnitY() * drpy.y() + Rz * Ry * Vec3::UnitX() * drpy.x();
  // Angular velocity and the velocity of G's origin.
  v_WG = Motion(w, dp);
}

}  // namespace fulcrum::sim
