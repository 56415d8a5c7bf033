// The YAML scenario loader (docs/scenarios.md).
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <algorithm>
#include <set>

#include <yaml-cpp/yaml.h>

#include "fulcrum/io/log.h"
#include "fulcrum/scenario/scenario.h"
#include "yaml_check.h"

namespace fulcrum::scenario {
namespace {

using detail::checkKeys;
using detail::Ctx;
using detail::join;
using detail::kindName;
using detail::requireMap;
using detail::toDouble;

constexpr double kDeg = M_PI / 180.0;
constexpr double kMaxGravity = 1000.0;  // [m/s^2], about 100 g: beyond it a typo, not a planet

double number(const Ctx& c, const YAML::Node& map, const char* k, const std::string& key, double dflt) {
  const YAML::Node n = map[k];
  return n ? toDouble(c, n, join(key, k)) : dflt;
}

double positive(const Ctx& c, const YAML::Node& map, const char* k, const std::string& key, double dflt) {
  const double x = number(c, map, k, key, dflt);
  if (!(x > 0)) c.fail(join(key, k), "expected a number > 0, got " + io::shortest(x), map[k]);
  return x;
}

double nonNegative(const Ctx& c, const YAML::Node& map, const char* k, const std::string& key, double dflt) {
  const double x = number(c, map, k, key, dflt);
  if (!(x >= 0)) c.fail(join(key, k), "expected a number >= 0, got " + io::shortest(x), map[k]);
  return x;
}

bool boolean(const Ctx& c, const YAML::Node& map, const char* k, const std::string& key, bool dflt) {
  const YAML::Node n = map[k];
  if (!n) return dflt;
  if (n.IsScalar()) {
    const std::string s = n.Scalar();
    if (s == "true") return true;
    if (s == "false") return false;
  }
  c.fail(join(key, k), "expected true or false, got " + kindName(n), n);
}

std::string text(const Ctx& c, const YAML::Node& map, const char* k, const std::string& key, const std::string& dflt) {
  const YAML::Node n = map[k];
  if (!n) return dflt;
  if (!n.IsScalar()) c.fail(join(key, k), "expected a string, got " + kindName(n), n);
  return n.Scalar();
}

std::string choice(const Ctx& c, const YAML::Node& map, const char* k, const std::string& key, const std::string& dflt,
                   std::initializer_list<const char*> options) {
  const std::string s = text(c, map, k, key, dflt);
  for (const char* o : options)
    if (s == o) return s;
  std::string list;
  std::size_t i = 0;
  for (const char* o : options) {
    list += (i == 0 ? "'" : (i + 1 == options.size() ? "' or '" : "', '")) + std::string(o);
    ++i;
  }
  c.fail(join(key, k), "expected " + list + "', got '" + s + "'", map[k]);
}

Vec3 vec3(const Ctx& c, const YAML::Node& map, const char* k, const std::string& key, const Vec3& dflt) {
  const YAML::Node n = map[k];
  if (!n) return dflt;
  if (!n.IsSequence() || n.size() != 3) c.fail(join(key, k), "expected a list of 3 numbers, got " + kindName(n), n);
  Vec3 v;
  for (int i = 0; i < 3; ++i) v[i] = toDouble(c, n[i], join(key, k) + "[" + std::to_string(i) + "]");
  return v;
}

// An angle: a number in radians, or "<number> deg".
double angle(const Ctx& c, const YAML::Node& n, const std::string& key) {
  if (!n.IsScalar()) c.fail(key, "expected an angle (radians, or '<number> deg'), got " + kindName(n), n);
  std::string s = n.Scalar();
  double scale = 1.0;
  const auto pos = s.find("deg");
  if (pos != std::string::npos && pos + 3 == s.size()) {
    s = s.substr(0, pos);
    while (!s.empty() && s.back() == ' ') s.pop_back();
    scale = kDeg;
  }
  double x = 0.0;
  if (parseNumber(s, x) != NumberStatus::Ok || !std::isfinite(x))
    c.fail(key, "expected an angle (radians, or '<number> deg'), got '" + n.Scalar() + "'", n);
  if (std::abs(x) > kMaxMagnitude) c.fail(key, "absurd value " + io::shortest(x) + " (magnitude above 1e9)", n);
  return x * scale;
}

// {joint: angle, ...} in file order.
std::vector<std::pair<std::string, double>> jointMap(const Ctx& c, const YAML::Node& n, const std::string& key, bool angles) {
  requireMap(c, n, key);
  std::vector<std::pair<std::string, double>> out;
  std::set<std::string> seen;
  for (const auto& kv : n) {
    const std::string j = kv.first.Scalar();
    if (!seen.insert(j).second) c.fail(join(key, j), "joint given twice", kv.first);
    out.emplace_back(j, angles ? angle(c, kv.second, join(key, j)) : toDouble(c, kv.second, join(key, j)));
  }
  return out;
}

// A pose {position: [..], rpy_deg: [..]}.
Transform pose(const Ctx& c, const YAML::Node& n, const std::string& key) {
  checkKeys(c, n, key, {"position", "rpy_deg"});
  return Transform(sim::rpyToMatrix(vec3(c, n, "rpy_deg", key, Vec3::Zero()) * kDeg),
                   vec3(c, n, "position", key, Vec3::Zero()));
}

void parseRobot(const Ctx& c, const YAML::Node& n, ScenarioSpec& s) {
  const std::string key = "robot";
  if (!n) c.fail(key, "missing (robot: {urdf: PATH})");
  checkKeys(c, n, key, {"urdf", "floating", "collisions"});
  const std::string urdf = text(c, n, "urdf", key, "");
  if (urdf.empty()) c.fail("robot.urdf", "missing (the URDF file, relative to the scenario file)", n);
  const std::filesystem::path p(urdf);
  s.model_path = p.is_absolute() ? urdf : (std::filesystem::path(s.base_dir) / p).lexically_normal().string();
  s.floating = boolean(c, n, "floating", key, true);
  s.collisions = boolean(c, n, "collisions", key, false);
}

void parsePhysics(const Ctx& c, const YAML::Node& n, ScenarioSpec& s) {
  const std::string key = "physics";
  sim::WorldConfig& w = s.config;
  double duration = 5.0;
  if (n) {
    checkKeys(c, n, key,
              {"dt", "control_every", "control_rate_hz", "integrator", "implicit_servo_damping", "duration", "max_velocity",
               "max_position", "gravity"});
    w.dt = positive(c, n, "dt", key, w.dt);
    if (w.dt > kMaxDt) c.fail("physics.dt", "expected at most 0.01 s, got " + io::shortest(w.dt), n["dt"]);
    if (w.dt < kMinDt)
      c.fail("physics.dt", "expected at least 1e-06 s (1 us), got " + io::shortest(w.dt), n["dt"]);
    w.max_velocity = positive(c, n, "max_velocity", key, w.max_velocity);
    w.max_position = positive(c, n, "max_position", key, w.max_position);
    if (n["control_every"] && n["control_rate_hz"])
      c.fail("physics.control_rate_hz", "give either control_every or control_rate_hz, not both", n["control_rate_hz"]);
    if (n["control_every"]) {
      const double k = toDouble(c, n["control_every"], "physics.control_every");
      if (k != std::floor(k) || k < 1 || k > 1e6)
        c.fail("physics.control_every", "expected an integer >= 1, got " + n["control_every"].Scalar(), n["control_every"]);
      w.control_every = static_cast<int>(k);
    } else if (n["control_rate_hz"]) {
      const double hz = positive(c, n, "control_rate_hz", key, 1000.0);
      const double k = 1.0 / (hz * w.dt);
      const double kr = std::round(k);
      if (kr < 1 || std::abs(k - kr) > 1e-9 * kr)
        c.fail("physics.control_rate_hz", "1 / (rate x dt) must be a whole number of physics steps, got " + io::shortest(k),
               n["control_rate_hz"]);
      w.control_every = static_cast<int>(kr);
    }
    const std::string integ = choice(c, n, "integrator", key, "semi_implicit_euler", {"semi_implicit_euler", "rk4"});
    w.integrator = integ == "rk4" ? sim::Integrator::RK4 : sim::Integrator::SemiImplicitEuler;
    w.implicit_servo_damping = boolean(c, n, "implicit_servo_damping", key, true);
    duration = positive(c, n, "duration", key, duration);
    s.gravity = vec3(c, n, "gravity", key, s.gravity);
    if (!(s.gravity.norm() <= kMaxGravity))
      c.fail("physics.gravity", "expected |g| <= " + io::shortest(kMaxGravity) + " m/s^2, got |g| = " +
                                    io::shortest(s.gravity.norm()),
             n["gravity"]);
  }
  try {
    setDuration(s, duration);
  } catch (const ScenarioError&) {
    c.fail("physics.duration", "needs more than 1e9 steps of dt = " + io::shortest(w.dt), n["duration"]);
  }
}

void parseSensors(const Ctx& c, const YAML::Node& n, ScenarioSpec& s) {
  const std::string key = "sensors";
  if (!n) return;
  checkKeys(c, n, key, {"zmp_min_force", "noise"});
  s.config.zmp_min_force = nonNegative(c, n, "zmp_min_force", key, s.config.zmp_min_force);
  if (const YAML::Node x = n["noise"]) {
    const std::string k = "sensors.noise";
    checkKeys(c, x, k, {"encoder_position", "encoder_velocity", "gyro", "force", "torque", "seed"});
    sim::SensorNoise& z = s.config.noise;
    z.encoder_position = nonNegative(c, x, "encoder_position", k, 0.0);
    z.encoder_velocity = nonNegative(c, x, "encoder_velocity", k, 0.0);
    z.gyro = nonNegative(c, x, "gyro", k, 0.0);
    z.force = nonNegative(c, x, "force", k, 0.0);
    z.torque = nonNegative(c, x, "torque", k, 0.0);
    if (const YAML::Node sd = x["seed"]) {
      const double v = toDouble(c, sd, k + ".seed");
      if (v != std::floor(v) || v < 0)
        c.fail(k + ".seed", "expected an integer in 0..1e9, got " + sd.Scalar(), sd);
      z.seed = static_cast<std::uint64_t>(v);
    }
  }
}

void parseGround(const Ctx& c, const YAML::Node& n, ScenarioSpec& s) {
  const std::string key = "ground";
  GroundSpec& g = s.ground;
  if (!n) return;
  requireMap(c, n, key);
  const std::string kind = choice(c, n, "kind", key, "static", {"static", "tilting", "scripted"});
  if (kind == "static") {
    checkKeys(c, n, key, {"kind", "pose"});
    g.kind = GroundSpec::Kind::Static;
    if (n["pose"]) g.pose = pose(c, n["pose"], "ground.pose");
  } else if (kind == "tilting") {
    checkKeys(c, n, key, {"kind", "axis", "pivot", "amplitude_deg", "frequency_hz", "phase_deg", "pose"});
    g.kind = GroundSpec::Kind::Tilting;
    g.axis = vec3(c, n, "axis", key, Vec3::UnitY());
    if (!(g.axis.norm() > 1e-9)) c.fail("ground.axis", "expected a non-zero vector", n["axis"]);
    g.pivot = vec3(c, n, "pivot", key, Vec3::Zero());
    g.amplitude_deg = number(c, n, "amplitude_deg", key, 15.0);
    if (std::abs(g.amplitude_deg) > 60) c.fail("ground.amplitude_deg", "expected at most 60 degrees, got " + io::shortest(g.amplitude_deg), n["amplitude_deg"]);
    g.frequency_hz = nonNegative(c, n, "frequency_hz", key, 1.0);
    g.phase_deg = number(c, n, "phase_deg", key, 0.0);
    if (n["pose"]) g.pose = pose(c, n["pose"], "ground.pose");
  } else {
    checkKeys(c, n, key, {"kind", "keys"});
    g.kind = GroundSpec::Kind::Scripted;
    const YAML::Node keys = n["keys"];
    if (!keys || !keys.IsSequence() || keys.size() == 0)
      c.fail("ground.keys", "expected a non-empty list of {t, position, rpy_deg}", keys ? keys : n);
    for (std::size_t i = 0; i < keys.size(); ++i) {
      const std::string k = "ground.keys[" + std::to_string(i) + "]";
      checkKeys(c, keys[i], k, {"t", "position", "rpy_deg"});
      if (!keys[i]["t"]) c.fail(k + ".t", "missing", keys[i]);
      sim::ScriptedGround::Key key2{nonNegative(c, keys[i], "t", k, 0.0), vec3(c, keys[i], "position", k, Vec3::Zero()),
                                    vec3(c, keys[i], "rpy_deg", k, Vec3::Zero()) * kDeg};
      if (!g.keys.empty() && !(key2.t > g.keys.back().t)) c.fail(k + ".t", "times must increase", keys[i]["t"]);
      g.keys.push_back(key2);
    }
  }
}

}  // namespace

// Stiffer than a sole point's (2e4 N/m, 200 N s/m): a humanoid lying on its
// collision geometry rests on a few slots. With these the public G1 and H1
// collapsing from standing stay within 1.8 cm of penetration and are stable at
// dt = 0.5 ms; the G1 diverges at 1 ms (docs/contact.md, "Collision geometry
// in a scenario").
sim::ContactParams defaultGeometryParams() {
  sim::ContactParams p;
  p.stiffness = 1.0e5;
  p.damping = 1.0e3;
  p.tangential_stiffness = 1.0e5;
  p.tangential_damping = 1.0e3;
  p.friction = 0.8;
  return p;
}

namespace {

// A compliant contact's parameters in mapping m (key k), the missing ones from `base`.
sim::ContactParams contactParams(const Ctx& c, const YAML::Node& m, const std::string& k, sim::ContactParams p) {
  p.stiffness = positive(c, m, "stiffness", k, p.stiffness);
  p.damping = nonNegative(c, m, "damping", k, p.damping);
  p.tangential_stiffness = positive(c, m, "tangential_stiffness", k, p.tangential_stiffness);
  p.tangential_damping = nonNegative(c, m, "tangential_damping", k, p.tangential_damping);
  p.friction = nonNegative(c, m, "friction", k, p.friction);
  return p;
}

// contact.geometry: {stiffness, ..., links: {LINK: {stiffness, ...}}} (robot.collisions).
void parseGeometryParams(const Ctx& c, const YAML::Node& n, ScenarioSpec& s) {
  const std::string key = "contact.geometry";
  if (!n) return;
  if (!n.IsMap()) c.fail(key, "expected a mapping of contact parameters, got " + kindName(n), n);
  checkKeys(c, n, key, {"stiffness", "damping", "tangential_stiffness", "tangential_damping", "friction", "links"});
  s.geometry_params = contactParams(c, n, key, s.geometry_params);
  const YAML::Node links = n["links"];
  if (!links) return;
  if (!links.IsMap()) c.fail(key + ".links", "expected a mapping of link names to contact parameters, got " + kindName(links), links);
  for (const auto& kv : links) {
    const std::string link = kv.first.Scalar(), k = key + ".links." + link;
    if (!kv.second.IsMap()) c.fail(k, "expected a mapping of contact parameters, got " + kindName(kv.second), kv.second);
    checkKeys(c, kv.second, k, {"stiffness", "damping", "tangential_stiffness", "tangential_damping", "friction"});
    s.geometry_link_params.emplace_back(link, contactParams(c, kv.second, k, s.geometry_params));
  }
  std::sort(s.geometry_link_params.begin(), s.geometry_link_params.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
}

void parseContact(const Ctx& c, const YAML::Node& n, ScenarioSpec& s) {
  const std::string key = "contact";
  if (!n) return;
  checkKeys(c, n, key, {"soles", "geometry"});
  parseGeometryParams(c, n["geometry"], s);
  const YAML::Node soles = n["soles"];
  if (!soles) return;
  if (!soles.IsSequence()) c.fail("contact.soles", "expected a list of soles, got " + kindName(soles), soles);
  std::set<std::string> names;
  for (std::size_t i = 0; i < soles.size(); ++i) {
    const std::string k = "contact.soles[" + std::to_string(i) + "]";
    const YAML::Node m = soles[i];
    checkKeys(c, m, k,
              {"name", "frame", "placement", "length", "width", "grid", "stiffness", "damping", "tangential_stiffness",
               "tangential_damping", "friction", "sensor_frame"});
    sim::SoleSpec sp;
    sp.frame = text(c, m, "frame", k, "");
    if (sp.frame.empty()) c.fail(k + ".frame", "missing (the model frame the sole is attached to)", m);
    sp.name = text(c, m, "name", k, sp.frame);
    if (!names.insert(sp.name).second) c.fail(k + ".name", "sole '" + sp.name + "' given twice", m);
    if (m["placement"]) sp.placement = pose(c, m["placement"], k + ".placement");
    sp.length = positive(c, m, "length", k, sp.length);
    sp.width = positive(c, m, "width", k, sp.width);
    if (const YAML::Node g = m["grid"]) {
      if (!g.IsSequence() || g.size() != 2) c.fail(k + ".grid", "expected [nx, ny], got " + kindName(g), g);
      int v[2];
      for (int a = 0; a < 2; ++a) {
        const double x = toDouble(c, g[a], k + ".grid[" + std::to_string(a) + "]");
        if (x != std::floor(x) || x < 2 || x > 64)
          c.fail(k + ".grid[" + std::to_string(a) + "]", "expected an integer in 2..64, got " + g[a].Scalar(), g[a]);
        v[a] = static_cast<int>(x);
      }
      sp.nx = v[0];
      sp.ny = v[1];
    }
    sp.params = contactParams(c, m, k, sp.params);
    s.soles.push_back(sp);
    s.sensor_frames.push_back(text(c, m, "sensor_frame", k, ""));
  }
}

ActuatorEntry actuator(const Ctx& c, const YAML::Node& m, const std::string& k, const ActuatorEntry& base_entry) {
  checkKeys(c, m, k, {"mode", "time_constant", "armature", "inertia", "position_gain", "effort_limit", "command", "rate"});
  ActuatorEntry e = base_entry;
  sim::ActuatorSpec& a = e.spec;
  if (m["mode"]) {
    const std::string mode = choice(c, m, "mode", k, "velocity", {"passive", "torque", "velocity", "position"});
    a.mode = mode == "passive" ? sim::ActuatorMode::Passive
             : mode == "torque" ? sim::ActuatorMode::Torque
             : mode == "velocity" ? sim::ActuatorMode::Velocity
                                  : sim::ActuatorMode::Position;
  }
  a.time_constant = positive(c, m, "time_constant", k, a.time_constant);
  a.armature = nonNegative(c, m, "armature", k, a.armature);
  a.inertia = nonNegative(c, m, "inertia", k, a.inertia);
  a.position_gain = nonNegative(c, m, "position_gain", k, a.position_gain);
  a.effort_limit = nonNegative(c, m, "effort_limit", k, a.effort_limit);
  if (m["command"]) {
    e.has_command = true;
    e.command = number(c, m, "command", k, 0.0);
  }
  e.rate = number(c, m, "rate", k, e.rate);
  if (m["rate"] && !e.has_command) c.fail(k + ".rate", "needs a command (give 'command' too)", m["rate"]);
  return e;
}

void parseActuators(const Ctx& c, const YAML::Node& n, ScenarioSpec& s) {
  const std::string key = "actuators";
  if (!n) return;
  checkKeys(c, n, key, {"default", "joints"});
  if (n["default"]) {
    if (n["default"].IsScalar() && n["default"].Scalar() == "none") {
    } else {
      ActuatorEntry d;
      d.spec.mode = sim::ActuatorMode::Position;
      s.default_actuator = actuator(c, n["default"], "actuators.default", d);
    }
  }
  if (const YAML::Node j = n["joints"]) {
    requireMap(c, j, "actuators.joints");
    std::set<std::string> seen;
    for (const auto& kv : j) {
      const std::string name = kv.first.Scalar();
      if (!seen.insert(name).second) c.fail("actuators.joints." + name, "joint given twice", kv.first);
      ActuatorEntry a = s.default_actuator ? *s.default_actuator : ActuatorEntry{};
      if (!s.default_actuator) a.spec.mode = sim::ActuatorMode::Velocity;
      a = actuator(c, kv.second, "actuators.joints." + name, a);
      a.spec.joint = name;
      s.listed_actuators.push_back(a);
    }
  }
}

void parseCommands(const Ctx& c, const YAML::Node& n, ScenarioSpec& s) {
  if (!n.IsSequence()) c.fail("commands", "expected a list of {t, joint, value, rate}, got " + kindName(n), n);
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string k = "commands[" + std::to_string(i) + "]";
    checkKeys(c, n[i], k, {"t", "joint", "value", "rate"});
    for (const char* r : {"t", "joint", "value"})
      if (!n[i][r]) c.fail(k + "." + r, "missing", n[i]);
    CommandSpec cmd;
    cmd.t = nonNegative(c, n[i], "t", k, 0.0);
    if (stepsFor(cmd.t, s.config.dt) < 0) c.fail(k + ".t", "time " + io::shortest(cmd.t) + " is beyond 1e9 steps", n[i]["t"]);
    cmd.joint = text(c, n[i], "joint", k, "");
    bool known = false;
    for (const ActuatorEntry& a : s.listed_actuators) known = known || a.spec.joint == cmd.joint;
    if (!known && !s.default_actuator)
      c.fail(k + ".joint", "joint '" + cmd.joint + "' has no actuator (not in actuators.joints, no actuators.default)",
             n[i]["joint"]);
    cmd.value = number(c, n[i], "value", k, 0.0);
    cmd.rate = number(c, n[i], "rate", k, 0.0);
    s.commands.push_back(cmd);
  }
}

void parseInitial(const Ctx& c, const YAML::Node& n, ScenarioSpec& s) {
  const std::string key = "initial";
  if (!n) return;
  checkKeys(c, n, key, {"joints", "velocities", "base", "settle"});
  if (n["joints"]) s.q0 = jointMap(c, n["joints"], "initial.joints", true);
  if (n["velocities"]) s.v0 = jointMap(c, n["velocities"], "initial.velocities", false);
  if (const YAML::Node b = n["base"]) {
    const std::string k = "initial.base";
    checkKeys(c, b, k, {"position", "rpy_deg", "quaternion_wxyz", "linear_velocity", "angular_velocity"});
    if (!s.floating) c.fail(k, "given, but the robot has a fixed base (set robot.floating: true)", b);
    BaseSpec base;
    base.position = vec3(c, b, "position", k, Vec3::Zero());
    if (b["rpy_deg"] && b["quaternion_wxyz"]) c.fail(k, "give rpy_deg or quaternion_wxyz, not both", b);
    if (const YAML::Node q = b["quaternion_wxyz"]) {
      const std::string qk = k + ".quaternion_wxyz";
      if (!q.IsSequence() || q.size() != 4) c.fail(qk, "expected a list of 4 numbers [w, x, y, z], got " + kindName(q), q);
      Vec4 v;
      for (int i = 0; i < 4; ++i) v[i] = toDouble(c, q[i], qk + "[" + std::to_string(i) + "]");
      const double norm = v.norm();
      if (!(std::abs(norm - 1.0) <= 1e-6)) c.fail(qk, "norm " + io::shortest(norm) + " is not 1 (tolerance 1e-6)", q);
      v /= norm;
      base.orientation = Quat(v[0], v[1], v[2], v[3]);
    } else {
      base.orientation = Quat(sim::rpyToMatrix(vec3(c, b, "rpy_deg", k, Vec3::Zero()) * kDeg));
      base.orientation.normalize();
    }
    base.linear_velocity = vec3(c, b, "linear_velocity", k, Vec3::Zero());
    base.angular_velocity = vec3(c, b, "angular_velocity", k, Vec3::Zero());
    s.base = base;
  }
  s.settle = boolean(c, n, "settle", key, false);
}

void parseBalance(const Ctx& c, const YAML::Node& n, ScenarioSpec& s) {
  const std::string key = "controller.balance";
  checkKeys(c, n, key, {"support", "balance", "axes", "gains", "poles", "kind", "C", "CA", "CB", "omega_limit", "torque_offsets"});
  BalanceSpec b;
  const YAML::Node sup = n["support"];
  if (!sup || !sup.IsSequence() || sup.size() == 0)
    c.fail(key + ".support", "expected a non-empty list of {sole, pitch_joint, roll_joint}", sup ? sup : n);
  for (std::size_t i = 0; i < sup.size(); ++i) {
    const std::string k = key + ".support[" + std::to_string(i) + "]";
    checkKeys(c, sup[i], k, {"sole", "pitch_joint", "roll_joint"});
    control::SupportFoot f;
    f.sole = text(c, sup[i], "sole", k, "");
    if (f.sole.empty()) c.fail(k + ".sole", "missing (a sole name from contact.soles)", sup[i]);
    bool known = false;
    for (const auto& sp : s.soles) known = known || sp.name == f.sole;
    if (!known) c.fail(k + ".sole", "unknown sole '" + f.sole + "' (not in contact.soles)", sup[i]["sole"]);
    f.pitch_joint = text(c, sup[i], "pitch_joint", k, "");
    f.roll_joint = text(c, sup[i], "roll_joint", k, "");
    b.support.push_back(f);
  }
  b.balance = boolean(c, n, "balance", key, true);
  if (const YAML::Node ax = n["axes"]) {
    if (!ax.IsSequence()) c.fail(key + ".axes", "expected a list of 'pitch' and/or 'roll', got " + kindName(ax), ax);
    b.pitch = b.roll = false;
    for (std::size_t i = 0; i < ax.size(); ++i) {
      const std::string a = ax[i].IsScalar() ? ax[i].Scalar() : "";
      if (a == "pitch") b.pitch = true;
      else if (a == "roll") b.roll = true;
      else c.fail(key + ".axes[" + std::to_string(i) + "]", "expected 'pitch' or 'roll', got " + kindName(ax[i]), ax[i]);
    }
  }
  if (n["gains"] && n["poles"]) c.fail(key + ".gains", "give either gains or poles, not both", n["gains"]);
  if (const YAML::Node g = n["gains"]) {
    checkKeys(c, g, key + ".gains", {"k_px", "k_py", "k_vx", "k_vy"});
    b.use_poles = false;
    for (const char* k : {"k_px", "k_py", "k_vx", "k_vy"})
      if (!g[k]) c.fail(key + ".gains." + k, "missing", g);
    b.gains.k_px = number(c, g, "k_px", key + ".gains", 0);
    b.gains.k_py = number(c, g, "k_py", key + ".gains", 0);
    b.gains.k_vx = number(c, g, "k_vx", key + ".gains", 0);
    b.gains.k_vy = number(c, g, "k_vy", key + ".gains", 0);
  } else if (const YAML::Node p = n["poles"]) {
    checkKeys(c, p, key + ".poles", {"a", "b"});
    b.pole_a = positive(c, p, "a", key + ".poles", b.pole_a);
    b.pole_b = positive(c, p, "b", key + ".poles", b.pole_b);
  }
  const std::string kind = choice(c, n, "kind", key, "2dof", {"1dof", "2dof"});
  b.kind = kind == "1dof" ? control::TorqueController::OneDof : control::TorqueController::TwoDof;
  for (auto [k, dst] : {std::pair<const char*, std::string*>{"C", &b.C}, {"CA", &b.CA}, {"CB", &b.CB}}) {
    *dst = text(c, n, k, key, *dst);
    try {
      control::parseTransferFunction(*dst);
    } catch (const std::invalid_argument& e) {
      c.fail(key + "." + k, std::string("bad transfer function '") + *dst + "': " + e.what(), n[k]);
    }
  }
  b.omega_limit = nonNegative(c, n, "omega_limit", key, 0.0);
  if (const YAML::Node o = n["torque_offsets"]) {
    if (!o.IsSequence()) c.fail(key + ".torque_offsets", "expected a list of {t, tau}, got " + kindName(o), o);
    for (std::size_t i = 0; i < o.size(); ++i) {
      const std::string k = key + ".torque_offsets[" + std::to_string(i) + "]";
      checkKeys(c, o[i], k, {"t", "tau"});
      control::TorqueOffset off{nonNegative(c, o[i], "t", k, 0.0), vec3(c, o[i], "tau", k, Vec3::Zero())};
      if (!b.offsets.empty() && off.t < b.offsets.back().t) c.fail(k + ".t", "offsets must be sorted by time", o[i]["t"]);
      b.offsets.push_back(off);
    }
  }
  s.balance = b;
}

void parseMotion(const Ctx& c, const YAML::Node& n, ScenarioSpec& s) {
  const std::string key = "motion";
  checkKeys(c, n, key, {"interpolation", "keyframes"});
  MotionSpec m;
  m.interpolation = control::parseInterpolation(
      choice(c, n, "interpolation", key, "minimum_jerk", {"minimum_jerk", "cubic_spline", "linear"}));
  const YAML::Node k = n["keyframes"];
  if (!k || !k.IsSequence() || k.size() == 0) c.fail("motion.keyframes", "expected a non-empty list of {t, joints}", k ? k : n);
  for (std::size_t i = 0; i < k.size(); ++i) {
    const std::string w = "motion.keyframes[" + std::to_string(i) + "]";
    checkKeys(c, k[i], w, {"t", "joints"});
    if (!k[i]["t"]) c.fail(w + ".t", "missing", k[i]);
    if (!k[i]["joints"]) c.fail(w + ".joints", "missing", k[i]);
    control::Keyframe f;
    f.t = nonNegative(c, k[i], "t", w, 0.0);
    if (!m.keyframes.empty() && !(f.t > m.keyframes.back().t)) c.fail(w + ".t", "keyframe times must increase", k[i]["t"]);
    for (const auto& [j, a] : jointMap(c, k[i]["joints"], w + ".joints", true)) f.angles.push_back({j, a});
    m.keyframes.push_back(std::move(f));
  }
  s.motion = std::move(m);
}

void parsePushes(const Ctx& c, const YAML::Node& n, ScenarioSpec& s) {
  if (!n.IsSequence()) c.fail("pushes", "expected a list of pushes, got " + kindName(n), n);
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string k = "pushes[" + std::to_string(i) + "]";
    checkKeys(c, n[i], k, {"t", "duration", "link", "force", "impulse", "direction_deg", "point", "offset", "torque"});
    PushSpec p;
    if (!n[i]["t"]) c.fail(k + ".t", "missing", n[i]);
    p.t = nonNegative(c, n[i], "t", k, 0.0);
    p.duration = positive(c, n[i], "duration", k, p.duration);
    if (stepsFor(p.t, s.config.dt) < 0 || stepsFor(p.duration, s.config.dt) < 0)
      c.fail(k, "time or duration beyond 1e9 steps", n[i]);
    p.link = text(c, n[i], "link", k, "");
    if (p.link.empty()) c.fail(k + ".link", "missing", n[i]);
    p.force = vec3(c, n[i], "force", k, Vec3::Zero());
    // A horizontal push by its impulse [N s] and direction (degrees from +x
    // towards +y): force = impulse / duration x (cos, sin, 0).
    if (n[i]["impulse"] || n[i]["direction_deg"]) {
      if (n[i]["force"]) c.fail(k + ".impulse", "give either force or impulse (with direction_deg), not both", n[i]["impulse"] ? n[i]["impulse"] : n[i]["direction_deg"]);
      if (!n[i]["impulse"]) c.fail(k + ".impulse", "missing (direction_deg needs an impulse)", n[i]);
      const double J = nonNegative(c, n[i], "impulse", k, 0.0);
      const double a = number(c, n[i], "direction_deg", k, 0.0) * kDeg;
      p.force = Vec3(std::cos(a), std::sin(a), 0.0) * (J / p.duration);
    }
    p.torque = vec3(c, n[i], "torque", k, Vec3::Zero());
    if (n[i]["point"] && n[i]["offset"]) c.fail(k + ".point", "give either point (world) or offset (link frame), not both", n[i]["point"]);
    p.world_point = static_cast<bool>(n[i]["point"]);
    p.point = vec3(c, n[i], "point", k, Vec3::Zero());
    p.offset = vec3(c, n[i], "offset", k, Vec3::Zero());
    s.pushes.push_back(p);
  }
}

void parseOutputs(const Ctx& c, const YAML::Node& n, ScenarioSpec& s) {
  const std::string key = "outputs";
  checkKeys(c, n, key, {"signals", "sticks_every", "figures", "view"});
  if (const YAML::Node sig = n["signals"]) {
    if (!sig.IsSequence()) c.fail("outputs.signals", "expected a list of signal groups, got " + kindName(sig), sig);
    s.outputs.signals.clear();
    for (std::size_t i = 0; i < sig.size(); ++i) {
      const std::string g = sig[i].IsScalar() ? sig[i].Scalar() : "";
      bool ok = false;
      for (const char* o : {"torque", "zmp", "foot_angle", "momentum", "com", "base", "joints"}) ok = ok || g == o;
      if (!ok)
        c.fail("outputs.signals[" + std::to_string(i) + "]",
               "expected one of torque, zmp, foot_angle, momentum, com, base, joints, got " + kindName(sig[i]), sig[i]);
      s.outputs.signals.push_back(g);
    }
  }
  s.outputs.sticks_every = nonNegative(c, n, "sticks_every", key, s.outputs.sticks_every);
  s.outputs.figures = boolean(c, n, "figures", key, s.outputs.figures);
  s.outputs.view = choice(c, n, "view", key, "side", {"side", "front"});
}

void parseMetrics(const Ctx& c, const YAML::Node& n, ScenarioSpec& s) {
  const std::string key = "metrics";
  checkKeys(c, n, key, {"kind", "fell", "max_lean_deg"});
  const std::string kind = choice(c, n, "kind", key, "auto", {"auto", "pendulum", "humanoid"});
  s.metrics = kind == "pendulum" ? MetricsKind::Pendulum : kind == "humanoid" ? MetricsKind::Humanoid : MetricsKind::Auto;
  s.max_lean_deg = nonNegative(c, n, "max_lean_deg", key, s.max_lean_deg);
  if (s.max_lean_deg >= 90.0)
    c.fail("metrics.max_lean_deg", "expected an angle below 90 deg, got " + io::shortest(s.max_lean_deg), n["max_lean_deg"]);
  if (const YAML::Node f = n["fell"]) {
    checkKeys(c, f, "metrics.fell", {"com_height_fraction", "max_airborne_s"});
    s.fell.com_height_fraction = nonNegative(c, f, "com_height_fraction", "metrics.fell", s.fell.com_height_fraction);
    if (s.fell.com_height_fraction >= 1)
      c.fail("metrics.fell.com_height_fraction", "expected a number below 1, got " + io::shortest(s.fell.com_height_fraction),
             f["com_height_fraction"]);
    s.fell.max_airborne_s = positive(c, f, "max_airborne_s", "metrics.fell", s.fell.max_airborne_s);
  }
}

}  // namespace

long stepsFor(double seconds, double dt) {
  if (!(dt > 0) || !std::isfinite(seconds) || seconds < 0) return -1;
  const double x = seconds / dt;
  if (!(x <= static_cast<double>(kMaxSteps) * (1 + 1e-9))) return -1;
  const double r = std::round(x);
  const long k = std::abs(x - r) <= 1e-9 * std::max(1.0, x) ? static_cast<long>(r) : static_cast<long>(std::ceil(x));
  return k > kMaxSteps ? -1 : k;
}

void setDuration(ScenarioSpec& s, double seconds) {
  const long n = stepsFor(seconds, s.config.dt);
  if (!(seconds > 0) || n < 0)
    throw ScenarioError(s.source + ": duration: expected a number of seconds in (0, 1e9 steps of dt = " +
                        io::shortest(s.config.dt) + "], got " + io::shortest(seconds));
  s.duration = seconds;
  s.steps = std::max(1L, n);
}

std::uint64_t scenarioHash(const ScenarioSpec& s) { return sim::fnv1a(s.text.data(), s.text.size()); }

ScenarioSpec parseScenarioText(const std::string& text, const std::string& source, const std::string& base_dir) {
  const Ctx c{source};
  ScenarioSpec s;
  s.source = source;
  s.text = text;
  s.base_dir = base_dir;
  YAML::Node doc;
  try {
    doc = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    c.fail("", "invalid YAML: " + e.msg + " (line " + std::to_string(e.mark.line + 1) + ")");
  }
  if (!doc || doc.IsNull()) c.fail("", "scenario file is empty (expected a YAML mapping)");
  try {
    checkKeys(c, doc, "",
              {"name", "description", "robot", "physics", "sensors", "ground", "contact", "actuators", "commands", "initial",
               "controller", "motion", "pushes", "outputs", "metrics"});
    s.name = doc["name"] ? (doc["name"].IsScalar() ? doc["name"].Scalar() : "") : std::filesystem::path(source).stem().string();
    if (s.name.empty() || s.name.find('/') != std::string::npos || s.name == "." || s.name == "..")
      c.fail("name", "expected a non-empty name without '/'", doc["name"]);
    s.description = doc["description"] && doc["description"].IsScalar() ? doc["description"].Scalar() : "";
    parseRobot(c, doc["robot"], s);
    parsePhysics(c, doc["physics"], s);
    parseSensors(c, doc["sensors"], s);
    parseGround(c, doc["ground"], s);
    parseContact(c, doc["contact"], s);
    parseActuators(c, doc["actuators"], s);
    if (doc["commands"]) parseCommands(c, doc["commands"], s);
    parseInitial(c, doc["initial"], s);
    if (const YAML::Node ctl = doc["controller"]) {
      checkKeys(c, ctl, "controller", {"balance"});
      if (ctl["balance"]) parseBalance(c, ctl["balance"], s);
    }
    if (doc["motion"]) parseMotion(c, doc["motion"], s);
    if (doc["pushes"]) parsePushes(c, doc["pushes"], s);
    if (doc["outputs"]) parseOutputs(c, doc["outputs"], s);
    if (doc["metrics"]) parseMetrics(c, doc["metrics"], s);
  } catch (const YAML::Exception& e) {
    c.fail("", "invalid YAML: " + e.msg + " (line " + std::to_string(e.mark.line + 1) + ")");
  }
  return s;
}

const std::string* InputFiles::find(const std::string& path) const {
  const auto it = std::lower_bound(files.begin(), files.end(), path,
                                   [](const std::pair<std::string, std::string>& f, const std::string& p) { return f.first < p; });
  return it != files.end() && it->first == path ? &it->second : nullptr;
}

void InputFiles::put(const std::string& path, std::string bytes) {
  const auto it = std::lower_bound(files.begin(), files.end(), path,
                                   [](const std::pair<std::string, std::string>& f, const std::string& p) { return f.first < p; });
  if (it != files.end() && it->first == path) {
    it->second = std::move(bytes);
  } else {
    files.emplace(it, path, std::move(bytes));
  }
}

bool readInputFile(const InputFiles* files, const std::string& path, const std::string& what, std::string& bytes,
                   std::string& error) {
  namespace fs = std::filesystem;
  if (files) {
    if (const std::string* b = files->find(path)) {
      bytes = *b;
      return true;
    }
    if (files->sealed) {
      error = "cannot open " + what + ": not among the in-memory input files";
      return false;
    }
  }
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) {
    error = "cannot open " + what + ": no such file";
    return false;
  }
  if (!fs::is_regular_file(st)) {
    error = "cannot read " + what + ": not a regular file";
    return false;
  }
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = "cannot read " + what + ": " + std::strerror(errno);
    return false;
  }
  bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  if (in.bad()) {
    error = "cannot read " + what + ": read error";
    return false;
  }
  return true;
}

ScenarioSpec loadScenario(const std::string& path) {
  namespace fs = std::filesystem;
  const std::string source = fs::path(path).filename().string();
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) throw ScenarioError(path + ": cannot open scenario: no such file");
  if (!fs::is_regular_file(st)) throw ScenarioError(path + ": cannot read scenario: not a regular file");
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError(path + ": cannot read scenario: " + std::strerror(errno));
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const fs::path abs = fs::absolute(path, ec);
  ScenarioSpec s = parseScenarioText(text, source, (ec ? fs::path(path) : abs).parent_path().string());
  s.path = ec ? path : abs.lexically_normal().string();
  return s;
}

}  // namespace fulcrum::scenario
