#include "fulcrum/sim/world.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

#include "fulcrum/engine/aba.h"
#include "fulcrum/engine/crba.h"
#include "fulcrum/engine/kinematics.h"
#include "fulcrum/engine/sincos.h"

namespace fulcrum::sim {

const char* integratorName(Integrator i) {
  switch (i) {
    case Integrator::SemiImplicitEuler: return "semi_implicit_euler";
    case Integrator::RK4: return "rk4";
  }
  return "unknown";
}

std::uint64_t fnv1a(const void* data, std::size_t n, std::uint64_t h) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 1099511628211ULL;
  }
  return h;
}

namespace {

std::string num(double x) { return formatNumber(x); }

// SplitMix64 step and a standard normal draw (Box-Muller) from two of them.
std::uint64_t splitmix(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

double gaussian(std::uint64_t& state) {
  const double u1 = (static_cast<double>(splitmix(state) >> 11) + 0.5) * 0x1.0p-53;  // (0, 1)
  const double u2 = static_cast<double>(splitmix(state) >> 11) * 0x1.0p-53;          // [0, 1)
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

// The rate of the rotation vector phi of R = R0 exp(phi) for the body angular
// velocity w (w^ = R^T dR/dt): phi' = dexp^-1_{-phi}(w) = w + phi x w / 2 +
// phi x (phi x w) / 12, to the order RK4 needs (the next term is fourth order in phi).
Vec3 dexpInv(const Vec3& phi, const Vec3& w) {
  const Vec3 c = phi.cross(w);
  return w + 0.5 * c + (1.0 / 12.0) * phi.cross(c);
}

}  // namespace

World::World(Model model, std::shared_ptr<const Ground> ground, std::vector<SoleSpec> soles,
             std::vector<ActuatorSpec> actuators, WorldConfig config, std::vector<std::string> sensor_frames,
             std::vector<GeometrySpec> geometries)
    : model_(std::move(model)),
      data_(model_),
      ground_(std::move(ground)),
      contact_(model_, soles, geometries),
      actuators_(std::move(actuators)),
      config_(config) {
  implicit_ = config_.implicit_servo_damping && config_.integrator == Integrator::SemiImplicitEuler;
  if (!ground_) throw std::invalid_argument("world: no ground");
  if (!model_.gravity.allFinite()) throw std::invalid_argument("world: gravity is not finite");
  if (!(config_.dt > 0.0) || !std::isfinite(config_.dt) || config_.dt > 0.1)
    throw std::invalid_argument("world: dt must be in (0, 0.1] s, got " + num(config_.dt));
  if (config_.control_every < 1) throw std::invalid_argument("world: control_every must be >= 1");
  if (!(config_.max_velocity > 0.0) || !(config_.max_position > 0.0))
    throw std::invalid_argument("world: divergence limits must be positive");

  // Actuators: resolve joints, reflected rotor inertias, gains and limits.
  for (const ActuatorSpec& s : actuators_) {
    const int j = model_.jointIndex(s.joint);
    if (j < 0) continue;  // reported below
    if (!(s.armature >= 0.0) || !std::isfinite(s.armature))
      throw ModelError("actuator on joint '" + s.joint + "': armature must be >= 0, got " + num(s.armature));
    model_.armature[model_.jointV(j)] += s.armature;
  }
  Data d0(model_);
  crba(model_, d0, model_.neutral());
  for (size_t a = 0; a < actuators_.size(); ++a) {
    const ActuatorSpec& s = actuators_[a];
    const int j = model_.jointIndex(s.joint);
    if (j < 0) throw ModelError("actuator " + std::to_string(a) + ": unknown joint '" + s.joint + "'");
    for (size_t b = 0; b < a; ++b)
      if (actuators_[b].joint == s.joint) throw ModelError("joint '" + s.joint + "' has two actuators");
    if (!(s.time_constant > 0.0) || !std::isfinite(s.time_constant))
      throw ModelError("actuator on joint '" + s.joint + "': time_constant must be positive, got " + num(s.time_constant));
    if (!(s.inertia >= 0.0) || !std::isfinite(s.inertia))
      throw ModelError("actuator on joint '" + s.joint + "': inertia must be >= 0, got " + num(s.inertia));
    if (!(s.effort_limit >= 0.0)) throw ModelError("actuator on joint '" + s.joint + "': effort_limit must be >= 0");
    if (!std::isfinite(s.position_gain) || s.position_gain < 0.0)
      throw ModelError("actuator on joint '" + s.joint + "': position_gain must be >= 0");
    const int iv = model_.jointV(j);
    act_v_.push_back(iv);
    act_q_.push_back(model_.jointQ(j));
    const double J = s.inertia > 0.0 ? s.inertia : d0.M(iv, iv);
    act_gain_.push_back(J / s.time_constant);
    const double limit = s.effort_limit > 0.0 ? s.effort_limit : model_.limits[j].effort;
    // A limit of 0 (URDF <limit effort="0">, urdfdom's value when the
    // attribute is left out) would silently clamp the servo to no torque at all.
    if (!(limit > 0.0))
      throw ModelError("actuator on joint '" + s.joint + "': the joint's effort limit is 0 (URDF <limit effort=\"0\">), "
                       "so the servo could apply no torque; give the joint an effort limit or the actuator an effort_limit");
    act_limit_.push_back(limit);
  }

  // Force/torque sensor frames, one per sole.
  for (size_t s = 0; s < contact_.soles().size(); ++s) {
    const std::string name = s < sensor_frames.size() && !sensor_frames[s].empty() ? sensor_frames[s]
                                                                                    : contact_.soles()[s].spec.frame;
    const int f = model_.frameIndex(name);
    if (f < 0) throw ModelError("sole '" + contact_.soles()[s].spec.name + "': unknown sensor frame '" + name + "'");
    if (model_.frames[f].body != contact_.soles()[s].body)
      throw ModelError("sole '" + contact_.soles()[s].spec.name + "': sensor frame '" + name +
                       "' is not on the sole's body");
    sensor_frame_.push_back(f);
  }

  const int nv = model_.nv;
  state_.q = model_.neutral();
  state_.v = VecX::Zero(nv);
  state_.contact.assign(static_cast<std::size_t>(contact_.numPoints() + contact_.numGeometryPoints()), ContactPointState());
  geom_contacts_.assign(static_cast<std::size_t>(contact_.numGeometryPoints()), GeometryContact());
  state_.commands.value.assign(actuators_.size(), 0.0);
  state_.commands.rate.assign(actuators_.size(), 0.0);
  state_.rng = config_.noise.seed;
  if (!(config_.noise.encoder_position >= 0.0) || !(config_.noise.encoder_velocity >= 0.0) ||
      !(config_.noise.gyro >= 0.0) || !(config_.noise.force >= 0.0) || !(config_.noise.torque >= 0.0) ||
      !std::isfinite(config_.noise.encoder_position + config_.noise.encoder_velocity + config_.noise.gyro +
                     config_.noise.force + config_.noise.torque))
    throw std::invalid_argument("world: sensor noise standard deviations must be finite and >= 0");
  state_.sensors.q = VecX::Zero(model_.njoints);
  state_.sensors.v = VecX::Zero(model_.njoints);
  state_.sensors.ft.assign(contact_.soles().size(), ForceTorqueReading());
  wrenches_.assign(contact_.soles().size(), SoleWrench());
  fext_.assign(model_.nb, Force::Zero());
  fuser_.assign(model_.nb, Force::Zero());
  tau_ = VecX::Zero(nv);
  for (VecX* x : {&a1_, &a2_, &a3_, &a4_, &v1_, &v2_, &v3_, &v4_, &vavg_}) *x = VecX::Zero(nv);
  q1_ = state_.q;
  qtmp_ = state_.q;
  state_.controller.reserve(256);
  scratch_ = state_;
  scratch_.controller.reserve(256);
  backup_ = state_;
  backup_.controller.reserve(256);
}

void World::setController(Controller* c) {
  controller_ = c;
  if (c) {
    backup_.controller.resize(c->stateSize());
    state_.controller.reserve(backup_.controller.size());
    scratch_.controller.reserve(backup_.controller.size());
  }
}

std::string World::checkQV(const VecX& q, const VecX& v) const {
  auto size = [&](const char* what, Eigen::Index got, int want) {
    return std::string(what) + " has size " + std::to_string(got) + ", model '" + model_.name + "' needs " +
           std::to_string(want);
  };
  if (q.size() != model_.nq) return size("q", q.size(), model_.nq);
  if (v.size() != model_.nv) return size("v", v.size(), model_.nv);
  for (int k = 0; k < model_.nq; ++k)
    if (!std::isfinite(q[k])) return "q of " + model_.coordinateName(k, false) + " is not finite";
  for (int k = 0; k < model_.nv; ++k)
    if (!std::isfinite(v[k])) return "v of " + model_.coordinateName(k, true) + " is not finite";
  if (model_.floating) {
    const double n = q.segment<4>(3).norm();
    if (std::abs(n - 1.0) > 1e-6) return "base quaternion norm " + num(n) + " is not 1";
  }
  return "";
}

void World::reset(const VecX& q, const VecX& v) {
  const std::string why = checkQV(q, v);
  if (!why.empty()) throw std::invalid_argument("reset: " + why);
  state_.q = q;
  if (model_.floating) state_.q.segment<4>(3) /= q.segment<4>(3).norm();
  state_.v = v;
  state_.t = 0.0;
  state_.step = 0;
  for (ContactPointState& c : state_.contact) c = ContactPointState();
  std::fill(state_.commands.value.begin(), state_.commands.value.end(), 0.0);
  std::fill(state_.commands.rate.begin(), state_.commands.rate.end(), 0.0);
  state_.rng = config_.noise.seed;
  clearSensors();
  clearInputs();
}

void World::clearInputs() {
  for (Force& f : fuser_) f = Force::Zero();
  step1_done_ = false;
}

void World::clearSensors() {
  SensorReadings& r = state_.sensors;
  r.t = 0.0;
  r.q.setZero();
  r.v.setZero();
  r.base_orientation = Quat::Identity();
  r.base_angular_velocity.setZero();
  for (ForceTorqueReading& f : r.ft) f = ForceTorqueReading();
}

void World::applyExternalWrench(int body, const Force& f) {
  if (body < 0 || body >= model_.nb) throw std::invalid_argument("applyExternalWrench: body index out of range");
  if (!f.m.allFinite()) throw std::invalid_argument("applyExternalWrench: wrench is not finite");
  fuser_[body] += f;
}

void World::integrate(const VecX& q, const VecX& vdt, VecX& out) const {
  out = q;
  int jq = 0, jv = 0;
  if (model_.floating) {
    const Quat Q = Quat(q[3], q[4], q[5], q[6]).normalized();
    out.segment<3>(0) += Q.toRotationMatrix() * vdt.segment<3>(3);
    const Vec3 w = vdt.segment<3>(0);
    const double th = w.norm();
    Quat dQ = Quat::Identity();
    if (th > 0.0) {
      double sh = 0.0, ch = 1.0;
      sinCos(0.5 * th, sh, ch);  // the engine's own, not libm's (sincos.h)
      const double s = sh / th;
      dQ = Quat(ch, s * w.x(), s * w.y(), s * w.z());
    }
    const Quat Qn = (Q * dQ).normalized();
    out[3] = Qn.w();
    out[4] = Qn.x();
    out[5] = Qn.y();
    out[6] = Qn.z();
    jq = 7;
    jv = 6;
  }
  for (int k = 0; k < model_.njoints; ++k) out[jq + k] += vdt[jv + k];
}

int World::actuatorIndex(const std::string& joint) const {
  for (size_t a = 0; a < actuators_.size(); ++a)
    if (actuators_[a].joint == joint) return static_cast<int>(a);
  return -1;
}

void World::computeActuatorTorques(const VecX& q, const VecX& v) {
  tau_.setZero();
  for (size_t a = 0; a < actuators_.size(); ++a) {
    const int iv = act_v_[a];
    const double cmd = state_.commands.value[a];
    double t = 0.0;
    switch (actuators_[a].mode) {
      case ActuatorMode::Passive: t = 0.0; break;
      case ActuatorMode::Torque: t = cmd; break;
      case ActuatorMode::Velocity: t = act_gain_[a] * (cmd - v[iv]); break;
      case ActuatorMode::Position: {
        const double wd = state_.commands.rate[a] + actuators_[a].position_gain * (cmd - q[act_q_[a]]);
        t = act_gain_[a] * (wd - v[iv]);
        break;
      }
    }
    const double lim = act_limit_[a];
    const bool saturated = t >= lim || t <= -lim;
    tau_[iv] = t > lim ? lim : (t < -lim ? -lim : t);
    // Linearly implicit damping (Euler): tau = K (w_d - v_new) = tau(v) - dt K qdd,
    // unless the servo is at its limit (then its torque does not depend on v).
    if (implicit_ && !saturated &&
        (actuators_[a].mode == ActuatorMode::Velocity || actuators_[a].mode == ActuatorMode::Position))
      data_.implicit_diagonal[iv] = config_.dt * act_gain_[a];
    else
      data_.implicit_diagonal[iv] = 0.0;
  }
}

void World::evaluateContact(const VecX& q, const VecX& v, double t, bool update_anchors) {
  forwardKinematics(model_, data_, q, v);
  contact_.compute(model_, data_, *ground_, t, state_.contact, update_anchors, fext_, wrenches_);
  contact_.computeGeometry(model_, data_, *ground_, t, config_.dt, state_.contact, update_anchors, fext_, geom_contacts_);
  for (int b = 0; b < model_.nb; ++b) fext_[b] += fuser_[b];
}

void World::evaluateDynamics(const VecX& q, const VecX& v, VecX& qdd) {
  computeActuatorTorques(q, v);
  qdd = abaWithKinematics(model_, data_, v, tau_, &fext_);
  if (!implicit_) return;
  // An implicit servo applies tau(v) - dt K qdd, which can pass its effort limit
  // when qdd opposes it: such a servo is saturated after all, so it is solved
  // again as a constant torque at the limit (each pass saturates at least one
  // more servo, so this ends; the order is fixed, so it is deterministic).
  for (std::size_t pass = 0; pass < actuators_.size(); ++pass) {
    bool changed = false;
    for (std::size_t a = 0; a < actuators_.size(); ++a) {
      const int iv = act_v_[a];
      const double D = data_.implicit_diagonal[iv];
      if (D == 0.0) continue;
      const double applied = tau_[iv] - D * qdd[iv];
      const double lim = act_limit_[a];
      if (applied > lim || applied < -lim) {
        tau_[iv] = applied > 0.0 ? lim : -lim;
        data_.implicit_diagonal[iv] = 0.0;
        changed = true;
      }
    }
    if (!changed) break;
    qdd = abaWithKinematics(model_, data_, v, tau_, &fext_);
  }
  // Report the torque the implicit servos applied.
  for (size_t a = 0; a < actuators_.size(); ++a) tau_[act_v_[a]] -= data_.implicit_diagonal[act_v_[a]] * qdd[act_v_[a]];
}

void World::evaluate(const VecX& q, const VecX& v, double t, bool update_anchors, VecX& qdd) {
  evaluateContact(q, v, t, update_anchors);
  evaluateDynamics(q, v, qdd);
}

void World::readSensors() {
  const Model& m = model_;
  state_.sensors.t = state_.t;
  for (int j = 0; j < m.njoints; ++j) {
    state_.sensors.q[j] = state_.q[m.jointQ(j)];
    state_.sensors.v[j] = state_.v[m.jointV(j)];
  }
  if (m.floating) {
    state_.sensors.base_orientation = Quat(state_.q[3], state_.q[4], state_.q[5], state_.q[6]);
    state_.sensors.base_angular_velocity = state_.v.segment<3>(0);
  }
  // The sensor measures what the foot exerts on the ground: minus the contact wrench.
  // (From the wrench about the body origin: body axes, then the sensor frame on the body.)
  for (size_t s = 0; s < contact_.soles().size(); ++s) {
    const Mat3& R = data_.oMi[contact_.soles()[s].body].R;
    const Force& Wb = wrenches_[s].wrench_body;
    const Force body_axes(Vec3(-(R.transpose() * Wb.ang())), Vec3(-(R.transpose() * Wb.lin())));
    state_.sensors.ft[s].wrench_sensor = m.frames[sensor_frame_[s]].placement.actInv(body_axes);
  }
  if (config_.noise.any()) addSensorNoise();
  // ZMP from the (possibly noisy) reading, with the sensor-to-sole geometry known on the foot.
  for (size_t s = 0; s < contact_.soles().size(); ++s) {
    const Sole& sole = contact_.soles()[s];
    const Frame& F = m.frames[sensor_frame_[s]];
    const Transform X_WF = data_.oMi[sole.body] * F.placement;
    ForceTorqueReading& r = state_.sensors.ft[s];
    const Transform X_FS = F.placement.inverse() * sole.sole_in_body;
    const Force G = X_FS.actInv(Force(Vec6(-r.wrench_sensor.m)));  // ground on foot, sole frame
    r.normal_force = G.lin().z();
    r.valid_zmp = r.normal_force > config_.zmp_min_force;
    if (r.valid_zmp) {
      r.zmp_sole = Vec3(-G.ang().y() / r.normal_force, G.ang().x() / r.normal_force, 0.0);
      r.zmp_world = (X_WF * X_FS).actPoint(r.zmp_sole);
    } else {
      r.zmp_sole.setZero();
      r.zmp_world.setZero();
    }
  }
}

void World::addSensorNoise() {
  const SensorNoise& n = config_.noise;
  std::uint64_t& g = state_.rng;
  for (int j = 0; j < model_.njoints; ++j) {
    if (n.encoder_position > 0) state_.sensors.q[j] += n.encoder_position * gaussian(g);
    if (n.encoder_velocity > 0) state_.sensors.v[j] += n.encoder_velocity * gaussian(g);
  }
  if (n.gyro > 0)
    for (int k = 0; k < 3; ++k) state_.sensors.base_angular_velocity[k] += n.gyro * gaussian(g);
  for (ForceTorqueReading& r : state_.sensors.ft) {
    if (n.torque > 0)
      for (int k = 0; k < 3; ++k) r.wrench_sensor.m[k] += n.torque * gaussian(g);
    if (n.force > 0)
      for (int k = 3; k < 6; ++k) r.wrench_sensor.m[k] += n.force * gaussian(g);
  }
}

bool World::checkState() {
  auto fail = [&](const std::string& what) {
    error_ = "simulation diverged at step " + std::to_string(state_.step + 1) + ", t = " + num(state_.t + config_.dt) +
             " s: " + what;
    return false;
  };
  for (int k = 0; k < model_.nq; ++k) {
    const double x = q1_[k];
    if (!std::isfinite(x)) return fail("q of " + model_.coordinateName(k, false) + " = " + num(x));
    if (std::abs(x) > config_.max_position)
      return fail("q of " + model_.coordinateName(k, false) + " = " + num(x) + " exceeds " + num(config_.max_position));
  }
  for (int k = 0; k < model_.nv; ++k) {
    const double x = v1_[k];
    if (!std::isfinite(x)) return fail("v of " + model_.coordinateName(k, true) + " = " + num(x));
    if (std::abs(x) > config_.max_velocity)
      return fail("v of " + model_.coordinateName(k, true) + " = " + num(x) + " exceeds " + num(config_.max_velocity));
  }
  return true;
}

Vec3 World::baseRate(const VecX& q, const VecX& v) const {
  if (!model_.floating) return Vec3::Zero();
  return Quat(q[3], q[4], q[5], q[6]).normalized().toRotationMatrix() * v.segment<3>(3);
}

Vec3 World::rk4Stage(double h, const VecX& vprev, const VecX& aprev, const Vec3& phi, double t, VecX& vout,
                     VecX& aout) {
  const VecX& q = state_.q;
  vout = state_.v;
  vout.noalias() += h * aprev;
  vavg_.noalias() = h * vprev;
  if (model_.floating) vavg_.head<3>() = phi;
  integrate(q, vavg_, qtmp_);
  const Vec3 rate = baseRate(qtmp_, vout);
  evaluate(qtmp_, vout, t, false, aout);
  return rate;
}

void World::step1() {
  if (step1_done_) return;
  // What this step may change before it is known to succeed: kept so that a
  // diverged step leaves the whole state as it was (copies of equal sizes: no
  // allocation).
  backup_.contact = state_.contact;
  backup_.commands = state_.commands;
  backup_.rng = state_.rng;
  backup_.sensors = state_.sensors;
  backup_controller_ = controller_;
  if (controller_) {
    backup_.controller.resize(controller_->stateSize());
    controller_->saveState(backup_.controller.data());
  }
  evaluateContact(state_.q, state_.v, state_.t, true);
  if (controlDue()) readSensors();
  step1_done_ = true;
}

StepStatus World::step() {
  step1();
  if (controller_ && controlDue()) controller_->update(state_.sensors, state_.commands);
  return step2();
}

void World::stepOrThrow() {
  if (step() != StepStatus::Ok) throw SimulationError(error_, state_.step + 1, state_.t + config_.dt);
}

bool World::setCommand(int actuator, double value, double rate) {
  if (actuator < 0 || actuator >= static_cast<int>(actuators_.size()) || !std::isfinite(value) || !std::isfinite(rate))
    return false;
  state_.commands.value[actuator] = value;
  state_.commands.rate[actuator] = rate;
  return true;
}

StepStatus World::step2() {
  step1();
  step1_done_ = false;
  StepStatus status = StepStatus::Diverged;
  try {
    status = advance();
  } catch (const std::exception& e) {  // a singular articulated inertia (aba)
    error_ = "simulation failed at step " + std::to_string(state_.step + 1) + ", t = " + num(state_.t + config_.dt) +
             " s: " + e.what();
  }
  if (status != StepStatus::Ok) undoStep();
  return status;
}

void World::undoStep() {
  // q, v, t and step are only written once the step succeeded; the rest is put back.
  state_.contact = backup_.contact;
  state_.commands = backup_.commands;
  state_.rng = backup_.rng;
  state_.sensors = backup_.sensors;
  if (controller_ && controller_ == backup_controller_ && backup_.controller.size() == controller_->stateSize())
    controller_->restoreState(backup_.controller.data());
}

StepStatus World::advance() {
  const double dt = config_.dt;
  const VecX& q = state_.q;
  const VecX& v = state_.v;
  if (config_.integrator == Integrator::SemiImplicitEuler) {
    evaluateDynamics(q, v, a1_);
    v1_ = v;
    v1_.noalias() += dt * a1_;
    vavg_.noalias() = dt * v1_;
    integrate(q, vavg_, q1_);
  } else {
    const double t = state_.t;
    // The base orientation is integrated in exponential coordinates about the
    // step's start (Munthe-Kaas RK4): R = R0 exp(phi), phi' = dexp^-1_{-phi}(w),
    // so each stage's rotation rate is its body angular velocity corrected by
    // dexp^-1; without it the orientation (and the momentum) would be second
    // order only. Joints and the base position are plain RK4.
    evaluateDynamics(q, v, a1_);
    const Vec3 pd1 = baseRate(q, v);
    const Vec3 k1 = model_.floating ? Vec3(v.head<3>()) : Vec3::Zero();
    const Vec3 phi2 = (0.5 * dt) * k1;
    const Vec3 pd2 = rk4Stage(0.5 * dt, v, a1_, phi2, t + 0.5 * dt, v2_, a2_);
    const Vec3 k2 = model_.floating ? dexpInv(phi2, v2_.head<3>()) : Vec3::Zero();
    const Vec3 phi3 = (0.5 * dt) * k2;
    const Vec3 pd3 = rk4Stage(0.5 * dt, v2_, a2_, phi3, t + 0.5 * dt, v3_, a3_);
    const Vec3 k3 = model_.floating ? dexpInv(phi3, v3_.head<3>()) : Vec3::Zero();
    const Vec3 phi4 = dt * k3;
    const Vec3 pd4 = rk4Stage(dt, v3_, a3_, phi4, t + dt, v4_, a4_);
    const Vec3 k4 = model_.floating ? dexpInv(phi4, v4_.head<3>()) : Vec3::Zero();
    // Velocities: v + dt/6 (a1 + 2 a2 + 2 a3 + a4).
    v1_ = v;
    v1_.noalias() += (dt / 6.0) * a1_;
    v1_.noalias() += (dt / 3.0) * a2_;
    v1_.noalias() += (dt / 3.0) * a3_;
    v1_.noalias() += (dt / 6.0) * a4_;
    // Positions from the averaged stage velocities; the base position from the
    // averaged world-frame rates (so it is not first order in the rotation).
    vavg_.noalias() = (dt / 6.0) * v;
    vavg_.noalias() += (dt / 3.0) * v2_;
    vavg_.noalias() += (dt / 3.0) * v3_;
    vavg_.noalias() += (dt / 6.0) * v4_;
    if (model_.floating) vavg_.head<3>() = (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    integrate(q, vavg_, q1_);
    if (model_.floating) q1_.segment<3>(0) = q.segment<3>(0) + (dt / 6.0) * (pd1 + 2.0 * pd2 + 2.0 * pd3 + pd4);
  }
  if (!checkState()) return StepStatus::Diverged;
  state_.q.swap(q1_);
  state_.v.swap(v1_);
  state_.t = static_cast<double>(state_.step + 1) * dt;  // no drift from repeated addition
  ++state_.step;
  for (Force& f : fuser_) f = Force::Zero();
  return StepStatus::Ok;
}

SimState World::save() const {
  SimState s = state_;
  s.controller.assign(controller_ ? controller_->stateSize() : 0, 0.0);
  if (controller_) controller_->saveState(s.controller.data());
  return s;
}

std::string World::validate(const SimState& s) const {
  auto sz = [](const char* what, std::size_t got, std::size_t want) {
    return std::string(what) + " has size " + std::to_string(got) + ", this world needs " + std::to_string(want);
  };
  if (std::string why = checkQV(s.q, s.v); !why.empty()) return why;
  if (s.contact.size() != state_.contact.size()) return sz("contact", s.contact.size(), state_.contact.size());
  if (s.commands.value.size() != actuators_.size()) return sz("commands", s.commands.value.size(), actuators_.size());
  if (s.commands.rate.size() != actuators_.size()) return sz("command rates", s.commands.rate.size(), actuators_.size());
  if (s.sensors.q.size() != model_.njoints) return sz("sensor q", s.sensors.q.size(), model_.njoints);
  if (s.sensors.v.size() != model_.njoints) return sz("sensor v", s.sensors.v.size(), model_.njoints);
  if (s.sensors.ft.size() != state_.sensors.ft.size()) return sz("sensor ft", s.sensors.ft.size(), state_.sensors.ft.size());
  if (s.step < 0) return "step " + std::to_string(s.step) + " is negative";
  if (!std::isfinite(s.t) || s.t < 0.0) return "t = " + num(s.t) + " is not a finite time >= 0";
  for (std::size_t i = 0; i < s.contact.size(); ++i) {
    if (!s.contact[i].anchor.allFinite()) return "contact point " + std::to_string(i) + " anchor is not finite";
    if (static_cast<int>(s.contact[i].status) > 2) return "contact point " + std::to_string(i) + " has a bad status";
  }
  for (std::size_t a = 0; a < actuators_.size(); ++a)
    if (!std::isfinite(s.commands.value[a]) || !std::isfinite(s.commands.rate[a]))
      return "command of the actuator on joint '" + actuators_[a].joint + "' is not finite";
  if (controller_ && s.controller.size() != controller_->stateSize())
    return sz("controller state", s.controller.size(), controller_->stateSize());
  return "";
}

void World::restore(const SimState& s) {
  const std::string why = validate(s);
  if (!why.empty()) throw std::invalid_argument("restore: " + why);
  state_ = s;
  clearInputs();
  if (controller_) controller_->restoreState(s.controller.data());
}

RobotInterface World::robotInterface() const {
  RobotInterface io;
  for (const ActuatorSpec& a : actuators_) io.actuators.push_back({a.joint, a.mode});
  for (std::size_t s = 0; s < contact_.soles().size(); ++s) {
    const SoleSpec& spec = contact_.soles()[s].spec;
    io.soles.push_back({spec.name, spec.frame, spec.placement, model_.frames[sensor_frame_[s]].name, spec.length, spec.width});
  }
  io.control_period = config_.dt * config_.control_every;
  return io;
}

namespace {
constexpr std::size_t kSensorsPerSole = 6 + 3 + 3 + 2;
constexpr std::size_t kHashBuffer = 512;  // doubles of controller state hashed from the stack
}

std::size_t World::stateSize() const {
  std::size_t n = 2 + model_.nq + model_.nv + 4 * state_.contact.size() + 2 * actuators_.size() + 2;
  n += 1 + 2 * model_.njoints + 4 + 3 + kSensorsPerSole * state_.sensors.ft.size();
  if (controller_) n += controller_->stateSize();
  return n;
}

void World::getState(double* out) const {
  const SimState& s = state_;
  std::size_t k = 0;
  out[k++] = static_cast<double>(s.step);
  out[k++] = s.t;
  for (int i = 0; i < model_.nq; ++i) out[k++] = s.q[i];
  for (int i = 0; i < model_.nv; ++i) out[k++] = s.v[i];
  for (const ContactPointState& c : s.contact) {
    for (int i = 0; i < 3; ++i) out[k++] = c.anchor[i];
    out[k++] = static_cast<double>(static_cast<int>(c.status));
  }
  for (double x : s.commands.value) out[k++] = x;
  for (double x : s.commands.rate) out[k++] = x;
  out[k++] = static_cast<double>(s.rng >> 32);
  out[k++] = static_cast<double>(s.rng & 0xffffffffULL);
  const SensorReadings& r = s.sensors;
  out[k++] = r.t;
  for (int i = 0; i < model_.njoints; ++i) out[k++] = r.q[i];
  for (int i = 0; i < model_.njoints; ++i) out[k++] = r.v[i];
  out[k++] = r.base_orientation.w();
  out[k++] = r.base_orientation.x();
  out[k++] = r.base_orientation.y();
  out[k++] = r.base_orientation.z();
  for (int i = 0; i < 3; ++i) out[k++] = r.base_angular_velocity[i];
  for (const ForceTorqueReading& f : r.ft) {
    for (int i = 0; i < 6; ++i) out[k++] = f.wrench_sensor.m[i];
    for (int i = 0; i < 3; ++i) out[k++] = f.zmp_sole[i];
    for (int i = 0; i < 3; ++i) out[k++] = f.zmp_world[i];
    out[k++] = f.normal_force;
    out[k++] = f.valid_zmp ? 1.0 : 0.0;
  }
  if (controller_) controller_->saveState(out + k);
}

bool World::setState(const double* in, std::size_t size) {
  const std::size_t want = stateSize();
  if (size != want) {
    error_ = "setState: " + std::to_string(size) + " values given, this world's state has " + std::to_string(want);
    return false;
  }
  auto integral = [](double x, double hi) { return std::isfinite(x) && x >= 0.0 && x <= hi && std::floor(x) == x; };
  // Read into the preallocated scratch state (same sizes as state_: no allocation).
  SimState& s = scratch_;
  s.contact = state_.contact;
  s.commands = state_.commands;
  s.sensors = state_.sensors;
  s.q = state_.q;
  s.v = state_.v;
  std::size_t k = 0;
  if (!integral(in[0], 9007199254740992.0)) {
    error_ = "setState: step " + num(in[0]) + " is not a non-negative integer";
    return false;
  }
  s.step = static_cast<long>(in[k++]);
  s.t = in[k++];
  for (int i = 0; i < model_.nq; ++i) s.q[i] = in[k++];
  for (int i = 0; i < model_.nv; ++i) s.v[i] = in[k++];
  for (std::size_t c = 0; c < s.contact.size(); ++c) {
    for (int i = 0; i < 3; ++i) s.contact[c].anchor[i] = in[k++];
    const double st = in[k++];
    if (!integral(st, 2.0)) {
      error_ = "setState: contact point " + std::to_string(c) + " status " + num(st) + " is not 0, 1 or 2";
      return false;
    }
    s.contact[c].status = static_cast<PointContact>(static_cast<int>(st));
  }
  for (double& x : s.commands.value) x = in[k++];
  for (double& x : s.commands.rate) x = in[k++];
  const double hi = in[k++], lo = in[k++];
  if (!integral(hi, 4294967295.0) || !integral(lo, 4294967295.0)) {
    error_ = "setState: the noise generator words are not 32-bit integers";
    return false;
  }
  s.rng = (static_cast<std::uint64_t>(hi) << 32) | static_cast<std::uint64_t>(lo);
  SensorReadings& r = s.sensors;
  r.t = in[k++];
  for (int i = 0; i < model_.njoints; ++i) r.q[i] = in[k++];
  for (int i = 0; i < model_.njoints; ++i) r.v[i] = in[k++];
  r.base_orientation = Quat(in[k], in[k + 1], in[k + 2], in[k + 3]);
  k += 4;
  for (int i = 0; i < 3; ++i) r.base_angular_velocity[i] = in[k++];
  for (ForceTorqueReading& f : r.ft) {
    for (int i = 0; i < 6; ++i) f.wrench_sensor.m[i] = in[k++];
    for (int i = 0; i < 3; ++i) f.zmp_sole[i] = in[k++];
    for (int i = 0; i < 3; ++i) f.zmp_world[i] = in[k++];
    f.normal_force = in[k++];
    f.valid_zmp = in[k++] != 0.0;
  }
  s.controller.assign(in + k, in + size);
  const std::string why = validate(s);
  if (!why.empty()) {
    error_ = "setState: " + why;
    return false;
  }
  std::swap(state_, scratch_);
  clearInputs();
  if (controller_) controller_->restoreState(state_.controller.data());
  return true;
}

std::uint64_t World::stateHash() const {
  std::uint64_t h = fnv1a(&state_.step, sizeof(state_.step));
  h = fnv1a(&state_.t, sizeof(double), h);
  h = fnv1a(state_.q.data(), sizeof(double) * state_.q.size(), h);
  h = fnv1a(state_.v.data(), sizeof(double) * state_.v.size(), h);
  for (const ContactPointState& c : state_.contact) {
    h = fnv1a(c.anchor.data(), 3 * sizeof(double), h);
    const unsigned char st = static_cast<unsigned char>(c.status);
    h = fnv1a(&st, 1, h);
  }
  h = fnv1a(state_.commands.value.data(), sizeof(double) * state_.commands.value.size(), h);
  h = fnv1a(state_.commands.rate.data(), sizeof(double) * state_.commands.rate.size(), h);
  h = fnv1a(&state_.rng, sizeof(state_.rng), h);
  if (controller_) {
    // Through a buffer on the stack (const and allocation-free: concurrent
    // const calls share nothing); a controller state beyond it goes through the heap.
    const std::size_t n = controller_->stateSize();
    std::array<double, kHashBuffer> local;
    std::vector<double> big;
    double* buf = local.data();
    if (n > local.size()) {
      big.resize(n);
      buf = big.data();
    }
    controller_->saveState(buf);
    h = fnv1a(buf, sizeof(double) * n, h);
  }
  return h;
}

World::GeometryTouch World::geometryTouch(int g) const {
  GeometryTouch t;
  const Geometry& geo = contact_.geometries()[static_cast<std::size_t>(g)];
  for (int k = 0; k < geo.npoints; ++k) {
    const GeometryContact& c = geom_contacts_[static_cast<std::size_t>(geo.first_point - contact_.numPoints() + k)];
    if (c.status == PointContact::Lifted) continue;
    ++t.slots;
    t.depth = std::max(t.depth, c.depth);
    t.force += c.force;
  }
  return t;
}

}  // namespace fulcrum::sim
