#include "fulcrum/control/momentum_estimator.h"

#include "fulcrum/engine/centroidal.h"
#include "fulcrum/engine/kinematics.h"

namespace fulcrum::control {

MomentumEstimator::MomentumEstimator(const Model& model, const std::string& support_frame)
    : MomentumEstimator(model, support_frame, Transform::Identity()) {}

MomentumEstimator::MomentumEstimator(const Model& model, const std::string& support_frame, const Transform& placement)
    : model_(model), frame_(model.frameIndexOrThrow(support_frame)), placement_(placement), data_(model) {
  if (!model.floating)
    throw ModelError("momentum estimator: model '" + model.name + "' has a fixed base; the estimator needs the IMU of a floating base");
  if (model.frames[frame_].body < 0) throw ModelError("momentum estimator: frame '" + support_frame + "' is welded to the world");
  q_ = model.neutral();
  v_ = VecX::Zero(model.nv);
}

const BalanceState& MomentumEstimator::estimate(const SensorReadings& s) {
  const Model& m = model_;
  // Configuration: base at the origin with the IMU orientation, joints from the encoders.
  q_.head<3>().setZero();
  const Quat Q = s.base_orientation.normalized();
  q_[3] = Q.w();
  q_[4] = Q.x();
  q_[5] = Q.y();
  q_[6] = Q.z();
  for (int j = 0; j < m.njoints; ++j) q_[m.jointQ(j)] = s.q[j];
  // Velocity: gyro and encoders, with the root's linear velocity unknown (zero for now).
  v_.head<3>() = s.base_angular_velocity;
  v_.segment<3>(3).setZero();
  for (int j = 0; j < m.njoints; ++j) v_[m.jointV(j)] = s.v[j];
  forwardKinematics(m, data_, q_, v_);
  updateFramePlacements(m, data_);
  // The support point's velocity is linear in the root's linear velocity v_B:
  // v_S = (velocity with v_B = 0) + R v_B. Choose v_B so that v_S = 0.
  // (The support point's velocity: the frame's, moved to the point.)
  const Motion vF = frameVelocityWorldAligned(m, data_, frame_);
  const Vec3 off = data_.oMf[frame_].R * placement_.p;
  const Vec3 vS0 = vF.lin() + vF.ang().cross(off);
  const Mat3 R = Q.toRotationMatrix();
  v_.segment<3>(3) = -(R.transpose() * vS0);
  // The root's linear velocity v_B moves every moving body by the same world
  // velocity u = R v_B: P += M u and the momentum about data.origin gains
  // (sum m c) x u. No second kinematics pass (the poses do not depend on v).
  const Vec3 u = R * Vec3(v_.segment<3>(3));
  const Inertia& W = m.worldInertia();
  const double moving = data_.mass - W.m;
  const Vec3 mc = data_.mass * data_.rcom - W.m * (W.c - data_.origin);
  const Vec3 P = data_.hO.lin() + moving * u;
  const Vec3 Lo = data_.hO.ang() + mc.cross(u);
  // data() stays what forwardKinematics(q, v) with this v_B gives (callers read it).
  for (int i = 0; i < m.nb; ++i) data_.v[i].m.tail<3>() += u;
  data_.hO = Force(Lo, P);
  data_.vcom = data_.mass > 0.0 ? Vec3(P / data_.mass) : Vec3::Zero();
  data_.hg = Force(Vec3(Lo - data_.rcom.cross(P)), P);
  const Vec3 p = data_.oMf[frame_].actPoint(placement_.p);
  out_.support = p;
  out_.r_G = data_.com - p;
  out_.L = Lo - (p - data_.origin).cross(P);
  return out_;
}

BalanceState MomentumEstimator::truth(const VecX& q, const VecX& v) {
  forwardKinematics(model_, data_, q, v);
  updateFramePlacements(model_, data_);
  BalanceState b;
  b.support = data_.oMf[frame_].actPoint(placement_.p);
  b.r_G = data_.com - b.support;
  b.L = angularMomentumAbout(data_, b.support);
  return b;
}

Transform MomentumEstimator::framePose(int frame, const Transform& placement) const {
  return data_.oMf[frame] * placement;
}

}  // namespace fulcrum::control
