#include "commands.h"

#include <cerrno>
#include <cstdio>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "fulcrum/engine/engine.h"
#include "common.h"
#include "evaluate.h"
#include "states.h"


namespace fulcrum::cli {

namespace {

using ojson = nlohmann::ordered_json;

// A finite number, or null for an absent (infinite) limit.
ojson limitJson(double x) { return std::isfinite(x) ? ojson(x) : ojson(nullptr); }

ojson vec3(const Vec3& x) { return ojson::array({x.x(), x.y(), x.z()}); }

std::string g6(double x) {
  if (!std::isfinite(x)) return x > 0 ? "inf" : (x < 0 ? "-inf" : "nan");
  return formatGeneral(x, 6);
}

std::string g6(const Vec3& x) {
  std::string s = "(";  // appended piecewise: GCC 12 warns (-Wrestrict) on a chain of operator+
  s.append(g6(x.x())).append(", ").append(g6(x.y())).append(", ").append(g6(x.z())).append(")");
  return s;
}

std::string pad(const std::string& s, std::size_t w) { return s.size() >= w ? s : s + std::string(w - s.size(), ' '); }

// Loader warnings go to stderr, and only once the command has succeeded (a
// failing command prints its one error line and nothing else).
void printWarnings(const std::vector<std::string>& warnings) {
  for (const std::string& w : warnings) std::cerr << "fulcrum: warning: " << oneLine(w) << "\n";
}

// Writes text to a file, or to standard output when path is empty.
void writeOutput(const std::string& text, const std::string& path) {
  if (path.empty()) {
    std::cout << text;
    std::cout.flush();
    if (!std::cout) throw InputError("(standard output): write failed");
    return;
  }
  writeOutputFile(path, text);
}

ojson infoJson(const Model& m, const ModelSummary& s, const std::vector<std::string>& warnings) {
  ojson j;
  j["name"] = s.name;
  j["base"] = s.floating ? "floating" : "fixed";
  j["links"] = s.links;
  j["bodies"] = s.bodies;
  j["nq"] = s.nq;
  j["nv"] = s.nv;
  j["mass"] = s.mass;
  j["height"] = s.height;
  ojson joints = ojson::array();
  for (int k = 0; k < m.njoints; ++k) {
    const JointLimits& L = m.limits[k];
    joints.push_back({{"name", m.joint_names[k]},
                      {"type", jointTypeName(m.joint_types[k])},
                      {"lower", limitJson(L.lower)},
                      {"upper", limitJson(L.upper)},
                      {"velocity", limitJson(L.velocity)},
                      {"effort", limitJson(L.effort)}});
  }
  j["joints"] = joints;
  j["warnings"] = warnings;
  return j;
}

std::string infoText(const Model& m, const ModelSummary& s, const std::string& path) {
  std::ostringstream o;
  o << s.name << " (" << (s.floating ? "floating" : "fixed") << " base), " << path << "\n";
  o << "  links " << s.links << ", moving bodies " << s.bodies << ", movable joints " << m.njoints << ", nq "
    << s.nq << ", nv " << s.nv << "\n";
  o << "  mass " << g6(s.mass) << " kg, height " << g6(s.height)
    << " m (z-extent of the link frame origins in the zero pose)\n";
  if (m.njoints == 0) {
    o << "  no movable joints\n";
    return o.str();
  }
  std::size_t w = 4;
  for (const std::string& n : m.joint_names) w = std::max(w, n.size());
  o << "  movable joints (engine order):\n";
  o << "    " << pad("#", 4) << pad("name", w + 2) << pad("type", 12) << pad("lower", 11) << pad("upper", 11)
    << pad("velocity", 11) << "effort\n";
  for (int k = 0; k < m.njoints; ++k) {
    const JointLimits& L = m.limits[k];
    o << "    " << pad(std::to_string(k), 4) << pad(m.joint_names[k], w + 2) << pad(jointTypeName(m.joint_types[k]), 12)
      << pad(g6(L.lower), 11) << pad(g6(L.upper), 11) << pad(g6(L.velocity), 11) << g6(L.effort) << "\n";
  }
  return o.str();
}

ojson sampleJson(const Model& m, const SampleResult& r, const std::vector<std::string>& links) {
  ojson s;
  ojson qdd = ojson::object();
  for (int j = 0; j < m.njoints; ++j) qdd[m.joint_names[j]] = r.qdd[j];
  s["qdd"] = qdd;
  if (m.floating) {
    s["base_acceleration"] = {{"linear", vec3(r.base_linear_acceleration)},
                              {"angular", vec3(r.base_angular_acceleration)}};
  } else {
    ojson bias = ojson::object();
    for (int j = 0; j < m.njoints; ++j) bias[m.joint_names[j]] = r.bias[j];
    s["bias"] = bias;
  }
  ojson M = ojson::array();
  for (int a = 0; a < m.njoints; ++a) {
    ojson row = ojson::array();
    for (int b = 0; b < m.njoints; ++b) row.push_back(r.mass_matrix(a, b));
    M.push_back(row);
  }
  s["mass_matrix"] = M;
  s["kinetic_energy"] = r.kinetic_energy;
  s["potential_energy"] = r.potential_energy;
  s["com"] = vec3(r.com);
  s["com_velocity"] = vec3(r.com_velocity);
  s["linear_momentum"] = vec3(r.linear_momentum);
  s["angular_momentum_com"] = vec3(r.angular_momentum_com);
  ojson lj = ojson::object();
  for (std::size_t k = 0; k < links.size(); ++k) {
    const Transform& X = r.links[k];
    ojson R = ojson::array();
    for (int i = 0; i < 3; ++i) R.push_back(ojson::array({X.R(i, 0), X.R(i, 1), X.R(i, 2)}));
    lj[links[k]] = {{"position", vec3(X.p)}, {"rotation", R}};
  }
  s["links"] = lj;
  return s;
}

}  // namespace

int runInfo(const InfoOptions& opt) {
  const LoadedModel lm = loadModel(opt.model, opt.floating, opt.load);
  const ModelSummary s = summarize(lm.model);
  const std::string text = opt.json ? infoJson(lm.model, s, lm.warnings).dump(2) + "\n" : infoText(lm.model, s, opt.model);
  writeOutput(text, "");
  printWarnings(lm.warnings);
  return kExitOk;
}

int runDynamics(const DynamicsOptions& opt) {
  const LoadedModel lm = loadModel(opt.model, opt.floating, opt.load);
  const std::string text = readFile(opt.input, "input file");
  const DynamicsInput in = parseDynamicsInput(text, opt.input, lm.model);

  Model model = lm.model;  // a plain struct: the copy takes the input's gravity
  model.gravity = in.gravity;
  Data data(model);
  const std::vector<std::string> links = linkNames(model);

  ojson out;
  out["model"] = {{"name", model.name},
                  {"base", model.floating ? "floating" : "fixed"},
                  {"mass", model.totalMass()},
                  {"joints", model.joint_names}};
  ojson samples = ojson::array();
  for (std::size_t k = 0; k < in.samples.size(); ++k) {
    const SampleResult r = evaluate(model, data, in.samples[k]);
    if (!allFinite(r))
      throw InputError(opt.input + ": samples[" + std::to_string(k) +
                       "]: the dynamics are not finite for this state (singular mass matrix?)");
    samples.push_back(sampleJson(model, r, links));
  }
  out["samples"] = std::move(samples);
  writeOutput(out.dump(opt.compact ? -1 : 2) + "\n", opt.output);
  printWarnings(lm.warnings);
  return kExitOk;
}

int runDemo() {
  const std::string path = dataPath("robots/models/pendulum_foot.urdf");
  const LoadedModel lm = loadModel(path, false);
  const Model& m = lm.model;
  std::ostringstream o;
  o << "Fulcrum " << kVersion << ": the bundled robot (double inverted pendulum on a foot)\n\n";
  o << infoText(m, summarize(m), path);

  // One state: leaning forward at the ankle, the upper link bent back, moving.
  State st{m.neutral(), VecX::Zero(m.nv), VecX::Zero(m.nv)};
  const double q0[] = {0.1, -0.3}, v0[] = {0.5, -1.0};
  for (int j = 0; j < m.njoints && j < 2; ++j) {
    st.q[m.jointQ(j)] = q0[j];
    st.v[m.jointV(j)] = v0[j];
  }
  Data data(m);
  const SampleResult r = evaluate(m, data, st);

  std::size_t w = 5;
  for (const std::string& n : m.joint_names) w = std::max(w, n.size());
  o << "\ndynamics with tau = 0, gravity " << g6(m.gravity) << " m/s^2:\n";
  o << "    " << pad("joint", w + 2) << pad("q [rad]", 11) << pad("v [rad/s]", 11) << pad("qdd [rad/s^2]", 15)
    << "bias C v + g [N m]\n";
  for (int j = 0; j < m.njoints; ++j)
    o << "    " << pad(m.joint_names[j], w + 2) << pad(g6(st.q[m.jointQ(j)]), 11) << pad(g6(st.v[m.jointV(j)]), 11)
      << pad(g6(r.qdd[j]), 15) << g6(r.bias[j]) << "\n";
  o << "  mass matrix [kg m^2]:\n";
  for (int a = 0; a < m.njoints; ++a) {
    o << "    [";
    for (int b = 0; b < m.njoints; ++b) o << (b ? "  " : " ") << pad(g6(r.mass_matrix(a, b)), 11);
    o << "]\n";
  }
  o << "  kinetic energy " << g6(r.kinetic_energy) << " J, potential energy " << g6(r.potential_energy) << " J\n";
  o << "  CoM " << g6(r.com) << " m, CoM velocity " << g6(r.com_velocity) << " m/s\n";
  o << "  angular momentum about the CoM " << g6(r.angular_momentum_com) << " kg m^2/s\n";
  o << "\nfor JSON: fulcrum info MODEL.urdf --json, fulcrum dynamics MODEL.urdf --input STATES.json (docs/cli.md)\n";
  writeOutput(o.str(), "");
  printWarnings(lm.warnings);
  return kExitOk;
}

}  // namespace fulcrum::cli
