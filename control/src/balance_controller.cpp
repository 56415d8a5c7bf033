#include "fulcrum/control/balance_controller.h"

#include <cmath>

#include "fulcrum/engine/centroidal.h"
#include "fulcrum/engine/kinematics.h"

namespace fulcrum::control {
namespace {

const SoleInfo& soleByName(const RobotInterface& robot, const std::string& name, int& index) {
  index = robot.soleIndex(name);
  if (index >= 0) return robot.soles[index];
  std::string known;
  for (const SoleInfo& s : robot.soles) known += (known.empty() ? "'" : ", '") + s.name + "'";
  throw ModelError("balance controller: unknown sole '" + name + "' (the robot has " +
                   (known.empty() ? std::string("no soles") : known) + ")");
}

// The estimator on the first support sole (its centre is assumed at rest).
MomentumEstimator firstEstimator(const Model& m, const RobotInterface& robot, const BalanceControllerConfig& c) {
  if (c.support.empty()) throw ModelError("balance controller: no support foot");
  int idx = -1;
  const SoleInfo& s = soleByName(robot, c.support[0].sole, idx);
  return MomentumEstimator(m, s.frame, s.placement);
}

}  // namespace

BalanceController::BalanceController(const Model& m, const RobotInterface& robot, const BalanceControllerConfig& config)
    : config_(config), estimator_(firstEstimator(m, robot, config)) {
  if (!m.floating) throw ModelError("balance controller: model '" + m.name + "' has a fixed base");
  for (size_t k = 1; k < config_.offsets.size(); ++k)
    if (config_.offsets[k].t < config_.offsets[k - 1].t)
      throw std::invalid_argument("balance controller: torque offsets must be sorted by time");
  if (!(config_.omega_limit >= 0.0)) throw std::invalid_argument("balance controller: omega_limit must be >= 0");

  // Neutral-pose kinematics for the joint axes and the sole frames.
  Data d(m);
  forwardKinematics(m, d, m.neutral());
  updateFramePlacements(m, d);
  const double h = robot.control_period;
  if (!(h > 0.0) || !std::isfinite(h)) throw std::invalid_argument("balance controller: control period must be positive");

  for (const SupportFoot& sf : config_.support) {
    Foot f;
    const SoleInfo& sole = soleByName(robot, sf.sole, f.sole);
    for (const Foot& other : feet_)
      if (other.sole == f.sole) throw ModelError("balance controller: sole '" + sf.sole + "' listed twice");
    f.sole_frame = m.frameIndexOrThrow(sole.frame);
    f.sole_in_frame = sole.placement;
    // The sensor frame in the sole frame (both ride on the sole's body).
    const Transform Xsole = d.oMf[f.sole_frame] * f.sole_in_frame;
    const Transform Xsens = d.oMf[m.frameIndexOrThrow(sole.sensor_frame.empty() ? sole.frame : sole.sensor_frame)];
    f.sensor_in_sole = Xsole.inverse() * Xsens;

    const std::string* names[2] = {&sf.roll_joint, &sf.pitch_joint};
    for (int ax = 0; ax < 2; ++ax) {
      const std::string& jn = *names[ax];
      if (jn.empty()) continue;
      const char* axis_name = ax == 0 ? "roll" : "pitch";
      const int j = m.jointIndex(jn);
      if (j < 0) throw ModelError("balance controller: sole '" + sf.sole + "': unknown " + axis_name + " joint '" + jn + "'");
      const int a = robot.actuatorIndex(jn);
      if (a < 0 || robot.actuators[a].mode != ActuatorMode::Velocity)
        throw ModelError("balance controller: " + std::string(axis_name) + " joint '" + jn +
                         "' needs a velocity-mode actuator (the geared servo the contact-torque controller drives)");
      const int b = m.joint_body[j];
      const Vec3 axis_world = d.oMi[b].R * m.axis[b];
      const double c = (Xsole.R.transpose() * axis_world)[ax];
      if (std::abs(c) < 0.9)
        throw ModelError("balance controller: " + std::string(axis_name) + " joint '" + jn + "' does not turn sole '" +
                         sf.sole + "' about its " + (ax == 0 ? "x" : "y") + " axis (axis component " + formatNumber(c) + ")");
      const int sb = m.frames[f.sole_frame].body;
      const bool child_side = sb >= b && sb < m.subtree_end[b];
      f.act[ax] = a;
      f.sigma[ax] = (child_side ? 1.0 : -1.0) * (c > 0.0 ? 1.0 : -1.0);
      double lim = config_.omega_limit > 0.0 ? config_.omega_limit : m.limits[j].velocity;
      if (!(lim > 0.0) || !std::isfinite(lim)) lim = 1e3;
      f.ctrl[ax] = ContactTorqueController(config_.kind, config_.loop, h, lim);
    }
    feet_.push_back(f);
    sign_.push_back(Vec3(f.sigma[0], f.sigma[1], 0.0));
  }
  const size_t n = feet_.size();
  sole_pose_.assign(n, Transform::Identity());
  last_.foot_tau_desired.assign(n, Vec3::Zero());
  last_.foot_tau_measured.assign(n, Vec3::Zero());
  last_.foot_omega.assign(n, Vec3::Zero());
}

void BalanceController::update(const SensorReadings& s, Commands& cmd) {
  estimator_.estimate(s);
  const Data& d = estimator_.data();

  // Support point: the mean of the support soles' centres.
  Vec3 p = Vec3::Zero();
  for (size_t i = 0; i < feet_.size(); ++i) {
    sole_pose_[i] = estimator_.framePose(feet_[i].sole_frame, feet_[i].sole_in_frame);
    p += sole_pose_[i].p;
  }
  p /= static_cast<double>(feet_.size());
  BalanceState& st = last_.state;
  st.support = p;
  st.r_G = d.com - p;
  st.L = angularMomentumAbout(d, p);

  // Desired moment on the robot (eq. 12 plus the scripted offset).
  Vec3 tau = Vec3::Zero();
  if (config_.balance) tau = balanceTorque(config_.gains, st.L, st.r_G);
  const TorqueOffset* offset = nullptr;  // the last one whose time has come
  for (const TorqueOffset& o : config_.offsets) {
    if (o.t > s.t + 1e-12) break;
    offset = &o;
  }
  if (offset) tau += offset->tau;
  if (!config_.pitch) tau.y() = 0.0;
  if (!config_.roll) tau.x() = 0.0;
  tau.z() = 0.0;  // no yaw control at the feet
  last_.t = s.t;
  last_.tau_desired = tau;

  const double share = 1.0 / static_cast<double>(feet_.size());
  for (size_t i = 0; i < feet_.size(); ++i) {
    Foot& f = feet_[i];
    const Transform& Xsole = sole_pose_[i];
    // Desired moment of the sole on the ground, sole axes.
    const Vec3 want = -(Xsole.R.transpose() * tau) * share;
    // Measured: the sensor's wrench (sole on ground, sensor axes, about its origin) moved to the sole centre.
    const Force& w = s.ft[f.sole].wrench_sensor;
    const Vec3 F = f.sensor_in_sole.R * w.lin();
    const Vec3 got = f.sensor_in_sole.R * w.ang() + f.sensor_in_sole.p.cross(F);
    last_.foot_tau_desired[i] = want;
    last_.foot_tau_measured[i] = got;
    for (int ax = 0; ax < 2; ++ax) {
      if (f.act[ax] < 0) continue;
      const double wd = f.ctrl[ax].update(want[ax], got[ax]);
      last_.foot_omega[i][ax] = wd;
      cmd.value[f.act[ax]] = f.sigma[ax] * wd;
    }
  }
}

std::size_t BalanceController::stateSize() const {
  std::size_t n = 0;
  for (const Foot& f : feet_)
    for (int ax = 0; ax < 2; ++ax)
      if (f.act[ax] >= 0) n += f.ctrl[ax].stateSize();
  return n;
}

void BalanceController::saveState(double* out) const {
  for (const Foot& f : feet_)
    for (int ax = 0; ax < 2; ++ax)
      if (f.act[ax] >= 0) out = f.ctrl[ax].saveState(out);
}

void BalanceController::restoreState(const double* in) {
  for (Foot& f : feet_)
    for (int ax = 0; ax < 2; ++ax)
      if (f.act[ax] >= 0) in = f.ctrl[ax].restoreState(in);
}

}  // namespace fulcrum::control
