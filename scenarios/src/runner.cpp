// The scenario runner: world + controller construction (the URDF loaded once),
// pushes, the one step loop with its observers, checkpoints, the log header and
// the replay runner (docs/scenarios.md, docs/logs.md).
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <nlohmann/json.hpp>

#include "fulcrum/engine/centroidal.h"
#include "fulcrum/engine/kinematics.h"
#include "fulcrum/engine/rnea.h"
#include "fulcrum/io/log.h"
#include "fulcrum/robots/urdf_loader.h"
#include "fulcrum/scenario/collisions.h"
#include "fulcrum/scenario/scenario.h"
#include "fulcrum/version.h"

namespace fulcrum::scenario {

using ojson = nlohmann::ordered_json;

// ---- ScenarioController ----------------------------------------------------------

ScenarioController::ScenarioController(const sim::World& world, CommandScript script,
                                       const std::optional<control::BalanceControllerConfig>& balance,
                                       const std::optional<MotionSpec>& motion, const VecX& q0)
    : script_(std::move(script)) {
  const Model& m = world.model();
  if (motion) {
    VecX qj(m.njoints);
    for (int j = 0; j < m.njoints; ++j) qj[j] = q0[m.jointQ(j)];
    trajectory_ = std::make_unique<control::JointTrajectory>(m, motion->keyframes, motion->interpolation, qj);
    commander_ = std::make_unique<control::TrajectoryCommander>(*trajectory_, m, world.robotInterface().actuators);
  }
  if (balance) balance_ = std::make_unique<control::BalanceController>(world.model(), world.robotInterface(), *balance);
}

void ScenarioController::update(const sim::SensorReadings& sensors, sim::Commands& commands) {
  const std::size_t n = std::min(script_.value.size(), commands.value.size());
  for (std::size_t a = 0; a < n; ++a) {
    commands.value[a] = script_.value[a];
    commands.rate[a] = script_.rate[a];
  }
  if (!script_.changes.empty()) {
    const long k = std::lround(sensors.t / script_.dt);
    for (const CommandScript::Change& c : script_.changes) {
      if (c.step > k) break;
      if (c.actuator >= n) continue;
      commands.value[c.actuator] = c.value;
      commands.rate[c.actuator] = c.rate;
    }
  }
  if (commander_) commander_->write(sensors.t, commands);
  if (balance_) balance_->update(sensors, commands);
}

std::size_t ScenarioController::stateSize() const { return balance_ ? balance_->stateSize() : 0; }

void ScenarioController::saveState(double* out) const {
  if (balance_) balance_->saveState(out);
}

void ScenarioController::restoreState(const double* in) {
  if (balance_) balance_->restoreState(in);
}

// ---- soles -------------------------------------------------------------------

Transform solePose(const Model& m, const Data& d, const sim::SoleSpec& s) { return d.oMf[m.frameIndex(s.frame)] * s.placement; }

Vec3 soleCorner(const Transform& X, const sim::SoleSpec& s, int c) {
  const double a = (c == 1 || c == 2) ? 0.5 : -0.5, b = c >= 2 ? 0.5 : -0.5;
  return X.actPoint(Vec3(a * s.length, b * s.width, 0.0));
}

// ---- Runner ------------------------------------------------------------------

namespace {

[[noreturn]] void fail(const ScenarioSpec& s, const std::string& key, const std::string& msg) {
  throw ScenarioError(s.source + ": " + (key.empty() ? "" : key + ": ") + msg);
}

std::shared_ptr<const sim::Ground> makeGround(const GroundSpec& g) {
  switch (g.kind) {
    case GroundSpec::Kind::Tilting:
      return std::make_shared<sim::TiltingGround>(g.axis, g.pivot, g.amplitude_deg * M_PI / 180.0, g.frequency_hz,
                                                  g.phase_deg * M_PI / 180.0, g.pose);
    case GroundSpec::Kind::Scripted: return std::make_shared<sim::ScriptedGround>(g.keys);
    default: return std::make_shared<sim::StaticGround>(g.pose);
  }
}

std::string unknownJoint(const std::string& name, const Model& m) {
  return "unknown joint '" + name + "' (not a movable joint of model '" + m.name + "')";
}

// The URDF: read once (from the in-memory inputs first), hashed and parsed
// from the same bytes; physics.gravity set (the URDF has none).
Model loadModel(const ScenarioSpec& s, std::string& urdf, std::vector<std::string>& warnings) {
  std::string error;
  if (!readInputFile(s.files.get(), s.model_path, "URDF file", urdf, error)) fail(s, "robot.urdf", s.model_path + ": " + error);
  Model model;
  try {
    robots::UrdfResult loaded =
        robots::loadUrdfString(urdf, s.model_path, robots::UrdfOptions::with(s.floating, s.inertia_policy));
    model = std::move(loaded.model);
    warnings = std::move(loaded.warnings);
  } catch (const ModelError& e) {
    std::string msg = e.what();
    if (msg.rfind(s.model_path, 0) != 0) msg = s.model_path + ": " + msg;
    fail(s, "robot.urdf", msg);
  }
  model.gravity = s.gravity;
  return model;
}

// The actuated joints in model joint order: each listed one, else the default
// actuator when the scenario has one.
std::vector<ActuatorEntry> actuatorsInJointOrder(const ScenarioSpec& s, const Model& model) {
  for (const ActuatorEntry& a : s.listed_actuators)
    if (model.jointIndex(a.spec.joint) < 0) fail(s, "actuators.joints." + a.spec.joint, unknownJoint(a.spec.joint, model));
  std::vector<ActuatorEntry> acts;
  for (int j = 0; j < model.njoints; ++j) {
    const std::string& name = model.joint_names[j];
    const auto it = std::find_if(s.listed_actuators.begin(), s.listed_actuators.end(),
                                 [&](const ActuatorEntry& a) { return a.spec.joint == name; });
    if (it != s.listed_actuators.end()) acts.push_back(*it);
    else if (s.default_actuator) {
      ActuatorEntry a = *s.default_actuator;
      a.spec.joint = name;
      acts.push_back(a);
    }
  }
  return acts;
}

// Sole and sensor frames, reported with their YAML keys.
void checkSoleFrames(const ScenarioSpec& s, const Model& model) {
  for (std::size_t k = 0; k < s.soles.size(); ++k) {
    const std::string w = "contact.soles[" + std::to_string(k) + "]";
    const int f = model.frameIndex(s.soles[k].frame);
    if (f < 0) fail(s, w + ".frame", "unknown frame '" + s.soles[k].frame + "' in model '" + model.name + "'");
    if (model.frames[f].body < 0)
      fail(s, w + ".frame", "frame '" + s.soles[k].frame + "' is welded to the world (set robot.floating: true)");
    const std::string& sf = s.sensor_frames[k];
    if (!sf.empty() && model.frameIndex(sf) < 0)
      fail(s, w + ".sensor_frame", "unknown frame '" + sf + "' in model '" + model.name + "'");
  }
}

// initial.joints / initial.velocities: names checked against the model, and
// a joint position within its limits. At a limit is a pose; beyond it is a
// typo (degrees for radians, say): the simulator has no joint stops to bring
// it back.
void checkInitialJoints(const ScenarioSpec& s, const Model& model) {
  for (const auto& [name, value] : s.q0) {
    const int j = model.jointIndex(name);
    if (j < 0) fail(s, "initial.joints." + name, unknownJoint(name, model));
    const JointLimits& L = model.limits[j];
    if (value < L.lower || value > L.upper)
      fail(s, "initial.joints." + name,
           formatNumber(value) + " is outside the joint limits [" + formatNumber(L.lower) + ", " +
               formatNumber(L.upper) + "] of the URDF");
  }
  for (const auto& [name, value] : s.v0)
    if (model.jointIndex(name) < 0) fail(s, "initial.velocities." + name, unknownJoint(name, model));
}

// The floating base's entries of q0 and v0 (v in the base frame) from initial.base.
void placeBase(const Model& model, const BaseSpec& base, VecX& q0, VecX& v0) {
  if (!model.floating) return;
  q0.segment<3>(0) = base.position;
  q0[3] = base.orientation.w();
  q0[4] = base.orientation.x();
  q0[5] = base.orientation.y();
  q0[6] = base.orientation.z();
  const Mat3 R = base.orientation.toRotationMatrix();
  v0.segment<3>(0) = R.transpose() * base.angular_velocity;
  v0.segment<3>(3) = R.transpose() * base.linear_velocity;
}

// initial.settle: how far to lower the robot along world z (at t = 0) for the
// sole points' normal springs to carry the weight's component along the
// ground normal, M (-g . n): sum_i k_i max(0, s - h_i) = M (-g . n), h_i the
// height of point i above the ground (along n) and s the sinking along n.
// Only the points that reach the ground count (a lifted foot, or the raised
// edge of a sole that is not parallel to the ground, carries nothing); the
// left side is piecewise linear and increasing in s, so it is solved exactly.
double settleDrop(const ScenarioSpec& s, const Model& model, const sim::Ground& ground, const VecX& q0) {
  if (!model.floating) fail(s, "initial.settle", "needs a floating base (robot.floating: true)");
  if (s.soles.empty()) fail(s, "initial.settle", "needs at least one sole (contact.soles)");
  Data d(model);
  forwardKinematics(model, d, q0);
  updateFramePlacements(model, d);
  centerOfMass(model, d, q0);
  Transform X_WG;
  Motion vg;
  ground.evaluate(0.0, X_WG, vg);
  const Vec3 normal = X_WG.R.col(2);
  const double load = -d.mass * model.gravity.dot(normal);
  if (!(load > 0.0)) fail(s, "initial.settle", "gravity does not press the robot onto the ground (physics.gravity)");
  std::vector<std::pair<double, double>> points;  // (height along the normal, stiffness)
  for (const sim::SoleSpec& sp : s.soles) {
    const Transform X = solePose(model, d, sp);
    for (int iy = 0; iy < sp.ny; ++iy)
      for (int ix = 0; ix < sp.nx; ++ix) {
        const Vec3 p = X.actPoint(Vec3(sp.length * (static_cast<double>(ix) / (sp.nx - 1) - 0.5),
                                       sp.width * (static_cast<double>(iy) / (sp.ny - 1) - 0.5), 0.0));
        points.emplace_back(X_WG.actInvPoint(p).z(), sp.params.stiffness);
      }
  }
  std::sort(points.begin(), points.end());
  // Walk up the sorted heights: with the first m points in contact the force
  // is K s - sum k_i h_i (K = sum k_i); the root is in [h_m-1, h_m].
  double K = 0.0, Kh = 0.0, sink = 0.0;
  for (std::size_t m = 0; m < points.size(); ++m) {
    K += points[m].second;
    Kh += points[m].second * points[m].first;
    sink = (load + Kh) / K;
    if (m + 1 == points.size() || sink <= points[m + 1].first) break;
  }
  // Moving the base by dz along world z moves the points by dz n_z along the ground normal.
  return sink / std::max(normal.z(), 1e-6);
}

// The command script: constant commands (position mode holds q0 without one),
// then the changes by step.
CommandScript commandScript(const ScenarioSpec& s, const Model& model, const std::vector<ActuatorEntry>& acts,
                            const VecX& q0) {
  CommandScript script;
  script.dt = s.config.dt;
  for (const ActuatorEntry& a : acts) {
    const int j = model.jointIndex(a.spec.joint);
    const double hold = a.spec.mode == sim::ActuatorMode::Position ? q0[model.jointQ(j)] : 0.0;
    script.value.push_back(a.has_command ? a.command : hold);
    script.rate.push_back(a.has_command ? a.rate : 0.0);
  }
  for (std::size_t i = 0; i < s.commands.size(); ++i) {
    const CommandSpec& c = s.commands[i];
    const auto it = std::find_if(acts.begin(), acts.end(), [&](const ActuatorEntry& a) { return a.spec.joint == c.joint; });
    if (model.jointIndex(c.joint) < 0) fail(s, "commands[" + std::to_string(i) + "].joint", unknownJoint(c.joint, model));
    if (it == acts.end()) fail(s, "commands[" + std::to_string(i) + "].joint", "joint '" + c.joint + "' has no actuator");
    script.changes.push_back({stepsFor(c.t, s.config.dt), static_cast<std::size_t>(it - acts.begin()), c.value, c.rate});
  }
  std::stable_sort(script.changes.begin(), script.changes.end(),
                   [](const CommandScript::Change& a, const CommandScript::Change& b) { return a.step < b.step; });
  return script;
}

// robot.collisions: the URDF's collision geometry, but on the bodies that
// carry a sole (a link with a sole uses the sole against the ground: the
// paper's F/T sensors and ZMP). contact.geometry.links must name links.
std::vector<sim::GeometrySpec> collisionGeometries(const ScenarioSpec& s, const Model& model, const std::string& urdf,
                                                   std::vector<std::string>& warnings) {
  CollisionOptions o;
  o.params = s.geometry_params;
  o.link_params = s.geometry_link_params;
  for (const auto& [link, params] : s.geometry_link_params) {
    const int f = model.frameIndex(link);
    if (f < 0 || model.frames[f].kind != Frame::Kind::Link)
      fail(s, "contact.geometry.links." + link, "unknown link '" + link + "' in model '" + model.name + "'");
  }
  for (const sim::SoleSpec& sole : s.soles) {
    const int body = model.frames[model.frameIndex(sole.frame)].body;  // checked by checkSoleFrames
    for (const Frame& f : model.frames)
      if (f.kind == Frame::Kind::Link && f.body == body &&
          std::find(o.skip_links.begin(), o.skip_links.end(), f.name) == o.skip_links.end())
        o.skip_links.push_back(f.name);
  }
  std::sort(o.skip_links.begin(), o.skip_links.end());
  CollisionGeometry g = loadCollisionGeometry(urdf, s.model_path, model, o);
  warnings.insert(warnings.end(), g.warnings.begin(), g.warnings.end());
  return std::move(g.geometries);
}

// The support soles: the balance controller's, or every sole.
std::vector<int> chooseSupportSoles(const ScenarioSpec& s, const std::vector<sim::Sole>& soles) {
  auto soleIndex = [&](const std::string& name) {
    for (std::size_t k = 0; k < soles.size(); ++k)
      if (soles[k].spec.name == name) return static_cast<int>(k);
    return -1;
  };
  std::vector<int> support;
  if (s.balance)
    for (const auto& f : s.balance->support) support.push_back(soleIndex(f.sole));
  else
    for (std::size_t k = 0; k < soles.size(); ++k) support.push_back(static_cast<int>(k));
  return support;
}

// The balance controller's configuration; gains from the poles are placed for
// the initial pose's CoG height above the support soles' mean.
control::BalanceControllerConfig balanceConfig(const ScenarioSpec& s, const Model& model,
                                               const std::vector<sim::Sole>& soles, const std::vector<int>& support,
                                               const VecX& q0) {
  const BalanceSpec& b = *s.balance;
  control::BalanceControllerConfig c;
  c.support = b.support;
  c.balance = b.balance;
  c.pitch = b.pitch;
  c.roll = b.roll;
  c.kind = b.kind;
  c.loop.C = control::parseTransferFunction(b.C);
  c.loop.CA = control::parseTransferFunction(b.CA);
  c.loop.CB = control::parseTransferFunction(b.CB);
  c.omega_limit = b.omega_limit;
  c.offsets = b.offsets;
  if (!b.use_poles) {
    c.gains = b.gains;
    return c;
  }
  Data d(model);
  forwardKinematics(model, d, q0);
  updateFramePlacements(model, d);
  centerOfMass(model, d, q0);
  Vec3 sp = Vec3::Zero();
  for (int k : support) sp += solePose(model, d, soles[k].spec).p;
  sp /= static_cast<double>(support.size());
  const double h = d.com.z() - sp.z();
  if (!(h > 0)) fail(s, "controller.balance.poles", "the centre of gravity is not above the support point at the initial pose");
  try {
    c.gains = control::BalanceGains::fromPoles(d.mass, h, model.gravity.norm(), b.pole_a, b.pole_b);
  } catch (const std::invalid_argument& e) {
    fail(s, "controller.balance.poles", e.what());
  }
  return c;
}

}  // namespace

Runner::Runner(const ScenarioSpec& spec) : spec_(spec), data_(Model{}) {
  const ScenarioSpec& s = spec_;
  Model model = loadModel(s, urdf_, model_warnings_);
  model_hash_ = io::modelFileHash(urdf_, model);
  try {
    ground_ = makeGround(s.ground);
  } catch (const std::invalid_argument& e) {
    fail(s, "ground", e.what());
  }
  const std::vector<ActuatorEntry> acts = actuatorsInJointOrder(s, model);
  std::vector<sim::ActuatorSpec> specs;
  for (const ActuatorEntry& a : acts) specs.push_back(a.spec);
  checkSoleFrames(s, model);

  // The initial state.
  checkInitialJoints(s, model);
  q0_ = model.neutral();
  v0_ = VecX::Zero(model.nv);
  for (const auto& [name, value] : s.q0) q0_[model.jointQ(model.jointIndex(name))] = value;
  for (const auto& [name, value] : s.v0) v0_[model.jointV(model.jointIndex(name))] = value;
  BaseSpec base = s.base.value_or(BaseSpec{});
  placeBase(model, base, q0_, v0_);
  if (s.settle) {
    base.position.z() -= settleDrop(s, model, *ground_, q0_);
    placeBase(model, base, q0_, v0_);
  }

  planPushes(model);
  CommandScript script = commandScript(s, model, acts, q0_);
  std::vector<sim::GeometrySpec> geometries;
  if (s.collisions) geometries = collisionGeometries(s, model, urdf_, model_warnings_);
  try {
    world_ = std::make_unique<sim::World>(std::move(model), ground_, s.soles, specs, s.config, s.sensor_frames,
                                          std::move(geometries));
  } catch (const ModelError& e) {
    fail(s, "", e.what());
  } catch (const std::invalid_argument& e) {
    fail(s, "", e.what());
  }
  sim::World& w = *world_;
  const Model& wm = w.model();
  data_ = Data(wm);

  support_ = chooseSupportSoles(s, w.contact().soles());
  if (s.balance) balance_cfg_ = balanceConfig(s, wm, w.contact().soles(), support_, q0_);
  try {
    controller_ = std::make_unique<ScenarioController>(w, std::move(script), balance_cfg_, s.motion, q0_);
  } catch (const ModelError& e) {
    fail(s, s.motion && !std::string(e.what()).starts_with("balance") ? "motion" : "controller.balance", e.what());
  } catch (const std::invalid_argument& e) {
    fail(s, std::string(e.what()).starts_with("balance") ? "controller.balance" : "motion", e.what());
  }
  w.setController(controller_.get());
  try {
    w.reset(q0_, v0_);
  } catch (const std::invalid_argument& e) {
    fail(s, "initial", e.what());
  }
  initial_ = w.save();

  if (s.metrics == MetricsKind::Auto) kind_ = (support_.size() >= 2 || wm.njoints >= 8) ? MetricsKind::Humanoid : MetricsKind::Pendulum;
  else kind_ = s.metrics;
}

// Pushes: the bodies they act on (one external wrench slot per body) and their steps.
void Runner::planPushes(const Model& model) {
  const ScenarioSpec& s = spec_;
  const double dt = s.config.dt;
  for (std::size_t i = 0; i < s.pushes.size(); ++i) {
    const PushSpec& p = s.pushes[i];
    const std::string key = "pushes[" + std::to_string(i) + "].link";
    const int f = model.frameIndex(p.link);
    if (f < 0) fail(s, key, "unknown link '" + p.link + "' in model '" + model.name + "'");
    const int body = model.frames[f].body;
    if (body < 0) fail(s, key, "link '" + p.link + "' is welded to the world (fixed base), nothing to push");
    Push e;
    e.first = stepsFor(p.t, dt);
    e.end = e.first + std::max(1L, stepsFor(p.duration, dt));
    e.body = body;
    e.frame = f;
    const auto it = std::find(ext_bodies_.begin(), ext_bodies_.end(), body);
    e.slot = static_cast<int>(it - ext_bodies_.begin());
    if (it == ext_bodies_.end()) {
      ext_bodies_.push_back(body);
      ext_names_.push_back(model.body_names[body]);
    }
    push_.push_back(e);
  }
  ext_.assign(ext_bodies_.size(), Force::Zero());
}

void Runner::reset() {
  world_->restore(initial_);
  // The scenario controller also when it is detached (external control).
  if (controller_ && controller_->stateSize() == initial_.controller.size())
    controller_->restoreState(initial_.controller.data());
}

sim::StepStatus Runner::step() {
  step1();
  return world_->step();  // step1 done: the controller when due, then step2
}

void Runner::step1() {
  if (world_->step1Pending()) return;
  applyPushes();
  world_->step1();
}

sim::StepStatus Runner::step2() {
  step1();
  return world_->step2();
}

void Runner::setExternalControl(bool external) {
  external_control_ = external;
  world_->setController(external ? nullptr : controller_.get());
}

void Runner::applyPushes() {
  sim::World& w = *world_;
  const long k = w.state().step;
  for (Force& f : ext_) f = Force::Zero();
  bool kin = false;
  const Model& m = w.model();
  for (std::size_t i = 0; i < push_.size(); ++i) {
    const Push& e = push_[i];
    if (k < e.first || k >= e.end) continue;
    const PushSpec& p = spec_.pushes[i];
    // The wrench goes to the World about the body origin (world axes): the
    // lever from the body origin to the push point.
    if (!kin) {
      forwardKinematics(m, data_, w.state().q);
      kin = true;
    }
    const Frame& F = m.frames[e.frame];
    const Transform& O = data_.oMi[F.body];
    ext_[static_cast<std::size_t>(e.slot)] +=
        p.world_point ? forceAtWorldPoint(data_, F.body, p.point, p.force, p.torque)
                      : forceAtOffset(Vec3(O.R * F.placement.actPoint(p.offset)), p.force, p.torque);
  }
  for (std::size_t e = 0; e < ext_.size(); ++e) w.applyExternalWrench(ext_bodies_[e], ext_[e]);
}

sim::StepStatus Runner::step(const std::vector<Force>& ext) {
  if (ext.size() != ext_bodies_.size()) throw std::invalid_argument("Runner::step: one wrench per external body");
  for (std::size_t e = 0; e < ext.size(); ++e) {
    world_->applyExternalWrench(ext_bodies_[e], ext[e]);
    ext_[e] = ext[e];
  }
  return world_->step();
}

sim::StepStatus Runner::run(const std::vector<RunObserver*>& observers) {
  for (RunObserver* o : observers) o->onStart(*this);
  sim::StepStatus status = sim::StepStatus::Ok;
  while (world_->state().step < spec_.steps) {
    status = stepObserved(observers);
    if (status != sim::StepStatus::Ok) break;
  }
  const std::string error = status == sim::StepStatus::Ok ? std::string() : world_->lastError();
  for (RunObserver* o : observers) o->onFinish(*this, error);
  return status;
}

sim::StepStatus Runner::stepObserved(const std::vector<RunObserver*>& observers) {
  for (RunObserver* o : observers) o->beforeStep(*this);
  const sim::StepStatus status = step();
  if (status == sim::StepStatus::Ok && !observers.empty()) {
    // The observers see a const Runner: the state cannot change until they return.
    step_hash_ = world_->stateHash();
    step_hash_valid_ = true;
    for (RunObserver* o : observers) o->onStep(*this);
    step_hash_valid_ = false;
  }
  return status;
}

std::uint64_t Runner::stateHash() const { return step_hash_valid_ ? step_hash_ : world_->stateHash(); }

io::Checkpoint Runner::checkpoint() const {
  io::Checkpoint c;
  c.state = world_->save();
  c.model_hash = model_hash_;
  c.scenario_hash = scenarioHash(spec_);
  c.state_hash = world_->stateHash();
  return c;
}

void Runner::restore(const io::Checkpoint& ck, const std::string& source) {
  if (ck.model_hash != model_hash_)
    throw ScenarioError(source + ": checkpoint taken with model hash " + io::hex64(ck.model_hash) + ", " +
                        spec_.model_path + " gives " + io::hex64(model_hash_));
  const std::uint64_t sh = scenarioHash(spec_);
  if (ck.scenario_hash != sh)
    throw ScenarioError(source + ": checkpoint taken in another scenario (scenario hash " + io::hex64(ck.scenario_hash) +
                        ", " + spec_.source + " has " + io::hex64(sh) + ")");
  if (ck.state.step > spec_.steps)
    throw ScenarioError(source + ": checkpoint at step " + std::to_string(ck.state.step) + ", beyond the scenario's " +
                        std::to_string(spec_.steps) + " steps");
  try {
    world_->restore(ck.state);
  } catch (const std::invalid_argument& e) {
    throw ScenarioError(source + ": " + e.what());
  }
#ifndef FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION  // fuzzers reach past the hash (docs/fuzzing.md)
  if (world_->stateHash() != ck.state_hash)
#else
  if (false)
#endif
    throw ScenarioError(source + ": corrupt checkpoint: state hash " + io::hex64(world_->stateHash()) +
                        " after restore, the checkpoint says " + io::hex64(ck.state_hash));
}

std::string Runner::logHeader(const std::string& start_checkpoint) const {
  const sim::World& w = *world_;
  ojson h;
  h["scenario_format"] = "yaml";
  h["scenario_schema"] = 2;
  h["scenario_path"] = spec_.path;
  h["scenario_source"] = spec_.source;
  h["scenario_base_dir"] = spec_.base_dir;
  h["scenario_yaml"] = spec_.text;
  h["scenario_name"] = spec_.name;
  h["duration"] = spec_.duration;
  h["model_name"] = w.model().name;
  h["model_path"] = spec_.model_path;
  h["model_hash"] = io::hex64(model_hash_);
  h["model_numbers_hash"] = io::hex64(io::modelHash(w.model()));
  h["floating"] = w.model().floating;
  const InertiaPolicy& ip = spec_.inertia_policy;
  h["inertia_policy"] = {{"strict_inertia", ip.strict_inertia},
                         {"balance_inertia", ip.balance_inertia},
                         {"weld_massless", ip.weld_massless},
                         {"massless_armature", ip.massless_armature}};
  h["gravity"] = {w.model().gravity.x(), w.model().gravity.y(), w.model().gravity.z()};
  h["dt"] = w.config().dt;
  h["control_every"] = w.config().control_every;
  h["integrator"] = sim::integratorName(w.config().integrator);
  h["planned_steps"] = spec_.steps;
  h["start_step"] = w.state().step;
  h["start_checkpoint"] = io::toHex(start_checkpoint);
  h["external_bodies"] = ext_names_;
  return h.dump();
}

std::unique_ptr<Runner> makeReplayRunner(const std::string& header_json, const std::string& source) {
  const ojson h = ojson::parse(header_json, nullptr, false);
  if (!h.is_object()) throw ScenarioError(source + ": corrupt header: not a JSON object");
  auto text = [&](const char* k, const std::string& dflt) {
    const auto it = h.find(k);
    return it == h.end() ? dflt : it->is_string() ? it->get<std::string>() : it->dump();
  };
  const std::string version = "log format " + text("format_version", "?") + ", Fulcrum " + text("engine_version", "?");
  const std::string format = text("scenario_format", "");
  if (format.empty() && h.contains("scenario"))
    throw ScenarioError(source + ": written by a JSON scenario (" + version +
                        "); this Fulcrum replays only YAML-scenario logs — re-run the scenario with 'fulcrum run'");
  if (format != "yaml")
    throw ScenarioError(source + ": not a scenario log this Fulcrum knows (" + version + ", scenario format '" + format +
                        "'); it replays only YAML-scenario logs");
  ScenarioSpec spec;
  try {
    spec = parseScenarioText(h.at("scenario_yaml").get<std::string>(), h.at("scenario_source").get<std::string>(),
                             h.at("scenario_base_dir").get<std::string>());
    spec.path = h.at("scenario_path").get<std::string>();
    spec.model_path = h.at("model_path").get<std::string>();
    setDuration(spec, h.at("duration").get<double>());
    // Logs written before the policy was recorded used the default one.
    if (const auto ip = h.find("inertia_policy"); ip != h.end()) {
      spec.inertia_policy.strict_inertia = ip->at("strict_inertia").get<bool>();
      spec.inertia_policy.balance_inertia = ip->at("balance_inertia").get<bool>();
      spec.inertia_policy.weld_massless = ip->at("weld_massless").get<bool>();
      const double a = ip->at("massless_armature").get<double>();
      if (!std::isfinite(a) || a < 0.0 || a > 1e9)
        throw ScenarioError("corrupt header: inertia_policy.massless_armature = " + formatNumber(a));
      spec.inertia_policy.massless_armature = a;
    }
    // The gravity the run used (logs written before it was recorded: the
    // scenario's, which was then always the default).
    if (const auto g = h.find("gravity"); g != h.end()) {
      const std::vector<double> gv = g->get<std::vector<double>>();
      if (gv.size() != 3 || !std::isfinite(gv[0]) || !std::isfinite(gv[1]) || !std::isfinite(gv[2]))
        throw ScenarioError("corrupt header: gravity is not 3 finite numbers");
      spec.gravity = Vec3(gv[0], gv[1], gv[2]);
    }
  } catch (const nlohmann::json::exception& e) {
    throw ScenarioError(source + ": corrupt header: " + e.what());
  } catch (const ScenarioError& e) {
    throw ScenarioError(source + " (recorded scenario) " + e.what());
  }
  std::unique_ptr<Runner> r;
  try {
    r = std::make_unique<Runner>(spec);
  } catch (const ScenarioError& e) {
    throw ScenarioError(source + " (recorded scenario) " + e.what());
  }
  // Logs of YAML scenarios written before the one rule set (no scenario_schema)
  // planned their steps with lround: refuse the few whose plan now differs.
  if (!h.contains("scenario_schema") && h.value("planned_steps", -1L) != r->plannedSteps())
    throw ScenarioError(source + ": written by a YAML scenario under the old step rule (" + version + ", " +
                        std::to_string(h.value("planned_steps", -1L)) + " planned steps, now " +
                        std::to_string(r->plannedSteps()) + "); re-run the scenario with 'fulcrum run'");
  return r;
}

// ---- LogObserver ---------------------------------------------------------------

LogObserver::LogObserver(std::string path, std::string start_checkpoint)
    : path_(std::move(path)), start_(std::move(start_checkpoint)) {}
LogObserver::~LogObserver() = default;

void LogObserver::onStart(const Runner& r) {
  layout_ = io::LogLayout::forWorld(r.world(), r.externalBodies(), r.externalNames());
  rec_.assign(layout_.recordBytes(), 0);
  writer_ = std::make_unique<io::LogWriter>(path_, r.logHeader(start_), layout_, r.modelHash());
}

void LogObserver::onStep(const Runner& r) {
  layout_.fill(r.world(), r.lastExternal(), rec_.data(), r.stateHash());
  writer_->append(rec_.data());
}

void LogObserver::onFinish(const Runner&, const std::string& error) { writer_->finish(error); }

long LogObserver::records() const { return writer_ ? writer_->records() : 0; }
std::uint64_t LogObserver::bytesWritten() const { return writer_ ? writer_->bytesWritten() : 0; }
std::uint64_t LogObserver::runHash() const { return writer_ ? writer_->runHash() : io::kFnvOffset; }

}  // namespace fulcrum::scenario
