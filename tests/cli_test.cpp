// The `fulcrum` command-line tool, run as a subprocess: `info`, `dynamics`
// (schema, closed-form expectations, world-axes base conventions, agreement
// with the library on the shared robots) and `demo`. Bad input: bad_input_test.cpp.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_run.h"
#include "fulcrum/engine/engine.h"
#include "fulcrum/robots/urdf_loader.h"
#include "test_util.h"

namespace fulcrum::test {
namespace {

using nlohmann::json;

const std::string kBundled = std::string(FULCRUM_SOURCE_DIR) + "/robots/models/pendulum_foot.urdf";
const std::string kPendulum = testData("cli/pendulum.urdf");
const std::string kFreeBody = testData("cli/free_body.urdf");
const std::string kMimic = testData("cli/mimic.urdf");

std::set<std::string> keysOf(const json& j) {
  std::set<std::string> k;
  for (const auto& it : j.items()) k.insert(it.key());
  return k;
}

Vec3 vec3(const json& j) {
  EXPECT_TRUE(j.is_array() && j.size() == 3) << j.dump();
  if (!j.is_array() || j.size() != 3) return Vec3::Constant(NAN);
  return Vec3(j[0].get<double>(), j[1].get<double>(), j[2].get<double>());
}

Mat3 mat3(const json& j) {
  Mat3 R = Mat3::Constant(NAN);
  EXPECT_TRUE(j.is_array() && j.size() == 3) << j.dump();
  if (!j.is_array() || j.size() != 3) return R;
  for (int i = 0; i < 3; ++i) R.row(i) = vec3(j[i]).transpose();
  return R;
}

json vecJson(const Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }

// One sample of the input format for a fixed or a floating model.
json sampleJson(const Model& m, const VecX& q_joints, const VecX& v_joints, const VecX& tau_joints) {
  json s{{"q", json::object()}, {"v", json::object()}, {"tau", json::object()}};
  for (int j = 0; j < m.njoints; ++j) {
    s["q"][m.joint_names[j]] = q_joints[j];
    s["v"][m.joint_names[j]] = v_joints[j];
    s["tau"][m.joint_names[j]] = tau_joints[j];
  }
  return s;
}

json baseJson(const Vec3& p, const Quat& Q, const Vec3& v_world, const Vec3& w_world) {
  return json{{"position", vecJson(p)},
              {"quaternion_wxyz", json::array({Q.w(), Q.x(), Q.y(), Q.z()})},
              {"linear_velocity", vecJson(v_world)},
              {"angular_velocity", vecJson(w_world)}};
}

// Runs `fulcrum dynamics` on an input document; expects success and nothing on
// stderr but loader warnings.
json dynamics(const std::string& urdf, const json& input, const std::vector<std::string>& extra = {}) {
  const std::string in = writeScratch("states.json", input.dump());
  std::vector<std::string> args{"dynamics", urdf, "--input", in};
  args.insert(args.end(), extra.begin(), extra.end());
  const CliRun r = runCli(args);
  EXPECT_TRUE(r.exited) << "signal " << r.signal;
  EXPECT_EQ(r.status, 0) << r.err;
  for (const std::string& line : r.errLines())  // only loader warnings (mimic joints) may appear
    EXPECT_EQ(line.rfind("fulcrum: warning: " + urdf + ": ", 0), 0u) << line;
  if (!r.exited || r.status != 0) return json();
  try {
    return json::parse(r.out);
  } catch (const json::exception& e) {
    ADD_FAILURE() << "stdout is not JSON: " << e.what() << "\n" << r.out.substr(0, 400);
    return json();
  }
}

Mat3 rotY(double q) { return Eigen::AngleAxisd(q, Vec3::UnitY()).toRotationMatrix(); }

// ---------------------------------------------------------------------------
// info

TEST(CliInfo, TextSummaryOfTheBundledRobot) {
  const CliRun r = runCli({"info", kBundled});
  ASSERT_TRUE(r.exited);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");
  for (const char* s : {"pendulum_foot (fixed base)", "links 4", "moving bodies 2", "nq 2, nv 2", "mass 2.8 kg",
                        "height 0.52 m"})
    EXPECT_NE(r.out.find(s), std::string::npos) << "missing '" << s << "' in\n" << r.out;
  // Joints in engine order with type and limits.
  const std::regex ankle(R"(0\s+ankle\s+revolute\s+-0\.8\s+0\.8\s+6\s+20)");
  const std::regex knee(R"(1\s+knee\s+revolute\s+-2\s+2\s+6\s+20)");
  EXPECT_TRUE(std::regex_search(r.out, ankle)) << r.out;
  EXPECT_TRUE(std::regex_search(r.out, knee)) << r.out;
  EXPECT_LT(r.out.find("ankle"), r.out.find("knee"));
}

TEST(CliInfo, JsonSummaryOfTheBundledRobot) {
  const CliRun r = runCli({"info", kBundled, "--json"});
  ASSERT_TRUE(r.exited);
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(keysOf(j), (std::set<std::string>{"name", "base", "links", "bodies", "nq", "nv", "mass", "height",
                                                "joints", "warnings"}));
  EXPECT_EQ(j["name"], "pendulum_foot");
  EXPECT_EQ(j["base"], "fixed");
  EXPECT_EQ(j["links"], 4);
  EXPECT_EQ(j["bodies"], 2);
  EXPECT_EQ(j["nq"], 2);
  EXPECT_EQ(j["nv"], 2);
  EXPECT_NEAR(j["mass"].get<double>(), 0.3 + 0.5 + 2.0, 1e-12);
  EXPECT_NEAR(j["height"].get<double>(), 0.02 + 0.1 + 0.4, 1e-12);  // sole to the top frame
  ASSERT_EQ(j["joints"].size(), 2u);
  const json& a = j["joints"][0];
  EXPECT_EQ(keysOf(a), (std::set<std::string>{"name", "type", "lower", "upper", "velocity", "effort"}));
  EXPECT_EQ(a["name"], "ankle");
  EXPECT_EQ(a["type"], "revolute");
  EXPECT_EQ(a["lower"].get<double>(), -0.8);
  EXPECT_EQ(a["upper"].get<double>(), 0.8);
  EXPECT_EQ(a["velocity"].get<double>(), 6.0);
  EXPECT_EQ(a["effort"].get<double>(), 20.0);
  EXPECT_EQ(j["joints"][1]["name"], "knee");
  EXPECT_EQ(j["joints"][1]["lower"].get<double>(), -2.0);
  EXPECT_EQ(j["warnings"], json::array());
}

TEST(CliInfo, FloatingBaseAddsSixDegreesOfFreedom) {
  const CliRun r = runCli({"info", kBundled, "--floating", "--json"});
  ASSERT_TRUE(r.exited);
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["base"], "floating");
  EXPECT_EQ(j["nq"], 9);  // position, quaternion, 2 joints
  EXPECT_EQ(j["nv"], 8);
  EXPECT_EQ(j["bodies"], 3);
  EXPECT_EQ(j["joints"].size(), 2u);  // the free-flyer is not a named joint
}

TEST(CliInfo, LoaderWarningsGoToStderr) {
  const CliRun r = runCli({"info", kMimic, "--json"});
  ASSERT_TRUE(r.exited);
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);  // stdout stays pure JSON
  ASSERT_EQ(j["warnings"].size(), 1u);
  EXPECT_NE(j["warnings"][0].get<std::string>().find("finger_right"), std::string::npos);
  const auto lines = r.errLines();
  ASSERT_EQ(lines.size(), 1u) << r.err;
  EXPECT_NE(lines[0].find("warning"), std::string::npos);
  EXPECT_NE(lines[0].find("finger_right"), std::string::npos);
  EXPECT_NE(lines[0].find("finger_left"), std::string::npos);
  EXPECT_NE(lines[0].find(kMimic), std::string::npos);
  // Limits of prismatic joints, and the link-origin height (fingers at z = 0.05).
  EXPECT_EQ(j["joints"][1]["type"], "prismatic");
  EXPECT_EQ(j["joints"][1]["upper"].get<double>(), 0.04);
  EXPECT_NEAR(j["height"].get<double>(), 0.05, 1e-15);
}

// The inertia policy's flags (docs/conventions.md, "Inertia policy") on the
// commands that load a URDF.
TEST(CliInfo, InertiaPolicyFlags) {
  const std::string dir = std::string(FULCRUM_TEST_DATA) + "/urdf_policy/";
  const std::string tri = dir + "triangle_small.urdf", massless = dir + "massless_subtree.urdf";
  // Default: loads, one warning line naming the file and the link.
  CliRun r = runCli({"info", tri, "--json"});
  ASSERT_TRUE(r.exited);
  EXPECT_EQ(r.status, 0) << r.err;
  ASSERT_EQ(r.errLines().size(), 1u) << r.err;
  EXPECT_NE(r.err.find("warning: " + tri + ": link 'finger'"), std::string::npos) << r.err;
  // --strict-inertia: the same text as a one-line error, exit 1, nothing on stdout.
  r = runCli({"info", tri, "--strict-inertia"});
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.out, "");
  ASSERT_EQ(r.errLines().size(), 1u) << r.err;
  EXPECT_NE(r.err.find("error: " + tri + ": link 'finger': principal moments of inertia"), std::string::npos) << r.err;
  r = runCli({"dynamics", massless, "--strict-inertia", "-i", kBundled});
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("joint 'gripper_joint'"), std::string::npos) << r.err;
  // --balance-inertia: loads, the warning says what was changed.
  r = runCli({"info", tri, "--balance-inertia"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("balanced to their mean 0.02025"), std::string::npos) << r.err;
  // --weld-massless removes the joint; --massless-armature keeps it.
  r = runCli({"info", massless, "--weld-massless", "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(json::parse(r.out)["nv"].get<int>(), 2);
  EXPECT_NE(r.err.find("welded (weld_massless)"), std::string::npos) << r.err;
  r = runCli({"info", massless, "--massless-armature", "0.01", "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(json::parse(r.out)["nv"].get<int>(), 3);
  EXPECT_NE(r.err.find("given armature 0.01"), std::string::npos) << r.err;
  // A bad armature value is a command-line error (exit 2) naming the flag.
  for (const char* bad : {"-1", "nan", "x"}) {
    r = runCli({"info", massless, "--massless-armature", bad});
    EXPECT_EQ(r.status, 2) << bad;
    EXPECT_NE(r.err.find("--massless-armature: expected a finite number >= 0"), std::string::npos) << r.err;
  }
}

TEST(CliInfo, SharedRobotsMatchTheirReadme) {
  FULCRUM_SKIP_WITHOUT_SHARED();
  // From ../shared/robots/README.md: links, movable joints, total mass, q = 0 z-span.
  struct Row {
    const char* file;
    int links, joints;
    double mass, height;
  };
  const Row rows[] = {
      {"nao/nao.urdf", 79, 42, 5.305, 0.569},
      {"atlas/atlas_convex_hull.urdf", 70, 30, 175.1, 1.86},
      {"h1/h1.urdf", 25, 19, 59.34, 1.67},
      {"g1/g1_29dof_rev_1_0.urdf", 39, 29, 33.34, 1.23},
      {"icub/iCubErzelli02.urdf", 213, 32, 33.06, 0.998},
      {"double_pendulum/double_pendulum.urdf", 3, 2, 0.701, 0.135},
      {"panda/panda.urdf", 13, 9, 17.45, 1.03},
      {"solo12/solo12.urdf", 17, 12, 2.5, 0.32},
  };
  for (const Row& row : rows) {
    const std::string path = sharedRobots() + "/" + row.file;
    // ../shared is there (else skipped above): each robot of its README must be too.
    if (!std::filesystem::exists(path)) {
      ADD_FAILURE() << path << " is missing from " << sharedRobots();
      continue;
    }
    SCOPED_TRACE(path);
    const CliRun r = runCli({"info", path, "--json"});
    ASSERT_TRUE(r.exited);
    ASSERT_EQ(r.status, 0) << r.err;
    const json j = json::parse(r.out);
    EXPECT_EQ(j["links"].get<int>(), row.links);
    EXPECT_EQ(static_cast<int>(j["joints"].size()), row.joints);
    EXPECT_NEAR(j["mass"].get<double>(), row.mass, 0.0006 * row.mass);  // the README rounds to 4 digits
    EXPECT_NEAR(j["height"].get<double>(), row.height, 0.0051);          // ... and this to 3
  }
}

// ---------------------------------------------------------------------------
// dynamics: schema

void expectLinkPoses(const json& links, const std::vector<std::string>& names) {
  ASSERT_TRUE(links.is_object());
  EXPECT_EQ(links.size(), names.size());
  for (const std::string& n : names) {
    ASSERT_TRUE(links.contains(n)) << n;
    const json& L = links[n];
    EXPECT_EQ(keysOf(L), (std::set<std::string>{"position", "rotation"}));
    EXPECT_TRUE(vec3(L["position"]).allFinite());
    const Mat3 R = mat3(L["rotation"]);
    EXPECT_LT((R.transpose() * R - Mat3::Identity()).norm(), 1e-12) << n;
    EXPECT_NEAR(R.determinant(), 1.0, 1e-12) << n;
  }
}

std::vector<std::string> urdfLinkNames(const std::string& path) {
  // Independent of the loader: the name attribute of every <link> element
  // outside XML comments (H1 and G1 carry a commented-out "world" link).
  const std::string text = std::regex_replace(readWhole(path), std::regex(R"(<!--[\s\S]*?-->)"), "");
  const std::regex link(R"re(<link\s+name\s*=\s*"([^"]+)")re");
  std::vector<std::string> names;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), link); it != std::sregex_iterator(); ++it)
    names.push_back((*it)[1]);
  return names;
}

TEST(CliDynamics, FixedBaseSchemaIsExact) {
  json in{{"samples", json::array()}};
  for (const auto& [a, k] : {std::pair{0.1, -0.3}, std::pair{-0.5, 1.2}})
    in["samples"].push_back({{"q", {{"ankle", a}, {"knee", k}}},
                             {"v", {{"ankle", 0.4}, {"knee", -0.7}}},
                             {"tau", {{"ankle", 1.0}, {"knee", -0.5}}}});
  const json out = dynamics(kBundled, in);
  ASSERT_FALSE(out.is_null());
  EXPECT_EQ(keysOf(out), (std::set<std::string>{"model", "samples"}));
  EXPECT_EQ(keysOf(out["model"]), (std::set<std::string>{"name", "base", "mass", "joints"}));
  EXPECT_EQ(out["model"]["name"], "pendulum_foot");
  EXPECT_EQ(out["model"]["base"], "fixed");
  EXPECT_NEAR(out["model"]["mass"].get<double>(), 2.8, 1e-12);
  EXPECT_EQ(out["model"]["joints"], json::array({"ankle", "knee"}));
  ASSERT_EQ(out["samples"].size(), 2u);
  const std::vector<std::string> links = urdfLinkNames(kBundled);
  ASSERT_EQ(links.size(), 4u);  // foot, lower, upper, top (welded to upper)
  for (const json& s : out["samples"]) {
    EXPECT_EQ(keysOf(s), (std::set<std::string>{"qdd", "bias", "mass_matrix", "kinetic_energy", "potential_energy",
                                                 "com", "com_velocity", "linear_momentum", "angular_momentum_com",
                                                 "links"}));
    EXPECT_EQ(keysOf(s["qdd"]), (std::set<std::string>{"ankle", "knee"}));
    EXPECT_EQ(keysOf(s["bias"]), (std::set<std::string>{"ankle", "knee"}));
    const json& M = s["mass_matrix"];
    ASSERT_EQ(M.size(), 2u);
    for (const json& row : M) ASSERT_EQ(row.size(), 2u);
    EXPECT_NEAR(M[0][1].get<double>(), M[1][0].get<double>(), 1e-14);
    EXPECT_GT(M[0][0].get<double>(), 0.0);
    EXPECT_GT(M[0][0].get<double>() * M[1][1].get<double>() - std::pow(M[0][1].get<double>(), 2), 0.0);
    for (const char* k : {"com", "com_velocity", "linear_momentum", "angular_momentum_com"})
      EXPECT_TRUE(vec3(s[k]).allFinite()) << k;
    EXPECT_GT(s["kinetic_energy"].get<double>(), 0.0);
    expectLinkPoses(s["links"], links);
  }
  // Link order follows the tree (engine order), the root first.
  EXPECT_EQ(out["samples"][0]["links"].begin().key(), "foot");
}

TEST(CliDynamics, FloatingBaseSchemaIsExact) {
  json s = {{"q", {{"ankle", 0.2}, {"knee", -0.1}}},
            {"v", {{"ankle", 0.0}, {"knee", 0.3}}},
            {"tau", {{"ankle", 0.0}, {"knee", 0.0}}},
            {"base", baseJson(Vec3(0, 0, 0.5), Quat::Identity(), Vec3(0.1, 0, 0), Vec3(0, 0.2, 0))}};
  const json out = dynamics(kBundled, {{"samples", {s}}}, {"--floating"});
  ASSERT_FALSE(out.is_null());
  EXPECT_EQ(out["model"]["base"], "floating");
  EXPECT_EQ(out["model"]["joints"], json::array({"ankle", "knee"}));
  const json& r = out["samples"][0];
  EXPECT_EQ(keysOf(r), (std::set<std::string>{"qdd", "base_acceleration", "mass_matrix", "kinetic_energy",
                                                 "potential_energy", "com", "com_velocity", "linear_momentum",
                                                 "angular_momentum_com", "links"}));
  EXPECT_EQ(keysOf(r["base_acceleration"]), (std::set<std::string>{"linear", "angular"}));
  EXPECT_TRUE(vec3(r["base_acceleration"]["linear"]).allFinite());
  EXPECT_TRUE(vec3(r["base_acceleration"]["angular"]).allFinite());
  ASSERT_EQ(r["mass_matrix"].size(), 2u);  // the joint-joint block only
  ASSERT_EQ(r["mass_matrix"][0].size(), 2u);
  expectLinkPoses(r["links"], urdfLinkNames(kBundled));
}

// ---------------------------------------------------------------------------
// dynamics: closed forms

TEST(CliDynamics, BundledRobotAtTheZeroPoseMatchesHandComputedInertia) {
  // Both links upright: the upper CoM is 0.3 m above the ankle and 0.2 m above
  // the knee, the lower CoM 0.05 m above the ankle (robots/models/pendulum_foot.urdf).
  const double Il = 4.5416666666666667e-4, Iu = 2.7083333333333333e-2;
  const double M11 = Il + 0.5 * 0.05 * 0.05 + Iu + 2.0 * 0.3 * 0.3;
  const double M12 = Iu + 2.0 * 0.2 * 0.3;
  const double M22 = Iu + 2.0 * 0.2 * 0.2;
  // Lean both links together by th at the ankle: gravity pulls them further
  // over, so holding them takes bias = -g sin(th) (sum m d) (an inverted pendulum).
  const double th = 0.25;
  json in{{"samples",
           {{{"q", {{"ankle", 0.0}, {"knee", 0.0}}}, {"v", {{"ankle", 0.0}, {"knee", 0.0}}},
             {"tau", {{"ankle", 0.0}, {"knee", 0.0}}}},
            {{"q", {{"ankle", th}, {"knee", 0.0}}}, {"v", {{"ankle", 0.0}, {"knee", 0.0}}},
             {"tau", {{"ankle", 0.0}, {"knee", 0.0}}}}}}};
  const json out = dynamics(kBundled, in);
  ASSERT_FALSE(out.is_null());
  const json& M = out["samples"][0]["mass_matrix"];
  EXPECT_NEAR(M[0][0].get<double>(), M11, 1e-12);
  EXPECT_NEAR(M[0][1].get<double>(), M12, 1e-12);
  EXPECT_NEAR(M[1][1].get<double>(), M22, 1e-12);
  EXPECT_NEAR(out["samples"][0]["bias"]["ankle"].get<double>(), 0.0, 1e-12);
  const json& b = out["samples"][1]["bias"];
  EXPECT_NEAR(b["ankle"].get<double>(), -9.81 * std::sin(th) * (0.5 * 0.05 + 2.0 * 0.3), 1e-12);
  EXPECT_NEAR(b["knee"].get<double>(), -9.81 * std::sin(th) * (2.0 * 0.2), 1e-12);
  // The CoM over the sole at q = 0 (foot CoM 0.01 m up): (0.3*0.01 + 0.5*0.07 + 2*0.32) / 2.8.
  const Vec3 com = vec3(out["samples"][0]["com"]);
  EXPECT_NEAR(com.z(), (0.3 * 0.01 + 0.5 * 0.07 + 2.0 * 0.32) / 2.8, 1e-12);
  EXPECT_NEAR(out["samples"][0]["potential_energy"].get<double>(), 9.81 * 2.8 * com.z(), 1e-12);
  EXPECT_NEAR(vec3(out["samples"][0]["links"]["top"]["position"]).z(), 0.52, 1e-12);
}

TEST(CliDynamics, SinglePendulumMatchesClosedForm) {
  // tests/data/cli/pendulum.urdf: pivot at (0, 0, 1), mass m at distance l
  // below it along the arm, inertia Iyy about the CoM; q about +y.
  const double m = 1.5, l = 0.8, Iyy = 2e-4;
  const Vec3 pivot(0, 0, 1);
  struct Case {
    double q, v, tau;
    Vec3 g;
  };
  const std::vector<Case> cases = {
      {0.3, 0.7, 0.0, Vec3(0, 0, -9.81)},  {-1.2, -2.0, 0.5, Vec3(0, 0, -9.81)},
      {2.5, 0.1, -3.0, Vec3(0, 0, -3.71)}, {0.4, 1.5, 0.0, Vec3(2.0, 0.5, -9.0)},  // tilted gravity
      {0.0, 0.0, 1.0, Vec3(0, 0, 0)},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE("q = " + std::to_string(c.q) + ", g = (" + std::to_string(c.g.x()) + ", " + std::to_string(c.g.z()) + ")");
    json in{{"gravity", vecJson(c.g)},
            {"samples", {{{"q", {{"hinge", c.q}}}, {"v", {{"hinge", c.v}}}, {"tau", {{"hinge", c.tau}}}}}}};
    const json out = dynamics(kPendulum, in);
    ASSERT_FALSE(out.is_null());
    const json& s = out["samples"][0];
    const double sq = std::sin(c.q), cq = std::cos(c.q);
    const Vec3 r(-l * sq, 0.0, -l * cq);  // CoM from the pivot: R_y(q) (0, 0, -l)
    const double I = m * l * l + Iyy;
    // Gravity torque about +y: (r x m g)_y = m (r_z g_x - r_x g_z); bias = -that.
    const double bias = -m * (r.z() * c.g.x() - r.x() * c.g.z());
    EXPECT_NEAR(s["mass_matrix"][0][0].get<double>(), I, 1e-13);
    EXPECT_NEAR(s["bias"]["hinge"].get<double>(), bias, 1e-12);
    EXPECT_NEAR(s["qdd"]["hinge"].get<double>(), (c.tau - bias) / I, 1e-12);
    if (c.g == Vec3(0, 0, -9.81) && c.tau == 0.0) {  // the textbook form, up to the small own inertia
      EXPECT_NEAR(s["qdd"]["hinge"].get<double>(), -(9.81 / l) * sq, 3e-4 * 9.81 / l);
    }
    const Vec3 com = pivot + r;
    const Vec3 vcom = Vec3(-l * cq, 0.0, l * sq) * c.v;
    EXPECT_LT((vec3(s["com"]) - com).norm(), 1e-13);
    EXPECT_LT((vec3(s["com_velocity"]) - vcom).norm(), 1e-13);
    EXPECT_LT((vec3(s["linear_momentum"]) - m * vcom).norm(), 1e-13);
    EXPECT_LT((vec3(s["angular_momentum_com"]) - Vec3(0, Iyy * c.v, 0)).norm(), 1e-13);
    EXPECT_NEAR(s["kinetic_energy"].get<double>(), 0.5 * I * c.v * c.v, 1e-13);
    EXPECT_NEAR(s["potential_energy"].get<double>(), -m * c.g.dot(com), 1e-12);
    // Links: the massless support at the origin, the arm at the pivot turned
    // by R_y(q), the bob welded 0.8 m down the arm.
    const json& L = s["links"];
    EXPECT_EQ(L.size(), 3u);
    EXPECT_LT(vec3(L["support"]["position"]).norm(), 1e-15);
    EXPECT_LT((mat3(L["support"]["rotation"]) - Mat3::Identity()).norm(), 1e-15);
    EXPECT_LT((vec3(L["arm"]["position"]) - pivot).norm(), 1e-15);
    EXPECT_LT((mat3(L["arm"]["rotation"]) - rotY(c.q)).norm(), 1e-15);
    EXPECT_LT((vec3(L["bob"]["position"]) - com).norm(), 1e-13);
    EXPECT_LT((mat3(L["bob"]["rotation"]) - rotY(c.q)).norm(), 1e-15);
  }
}

// The free body of tests/data/cli/free_body.urdf, independently of the engine.
struct FreeBody {
  double m = 2.0;
  Vec3 c = Vec3(0.1, -0.05, 0.2);  // CoM in the link frame
  Mat3 Ic;                          // inertia about the CoM, link axes
  FreeBody() {
    // URDF rpy: R = Rz(yaw) Ry(pitch) Rx(roll).
    const Mat3 Rr = (Eigen::AngleAxisd(0.5, Vec3::UnitZ()) * Eigen::AngleAxisd(-0.2, Vec3::UnitY()) *
                     Eigen::AngleAxisd(0.3, Vec3::UnitX()))
                        .toRotationMatrix();
    Ic = Rr * Vec3(0.1, 0.15, 0.2).asDiagonal() * Rr.transpose();
  }
};

TEST(CliDynamics, FreeBodyFollowsEulerEquations) {
  const FreeBody B;
  const Quat Q = Quat(0.8, 0.2, -0.3, 0.4).normalized();
  const Mat3 R = Q.toRotationMatrix();
  const Vec3 p(0.3, -1.0, 2.0), v_o(0.5, -0.2, 0.1), w(1.2, -0.7, 2.0);
  for (const Vec3& g : {Vec3(0, 0, 0), Vec3(0, 0, -9.81)}) {
    json in{{"gravity", vecJson(g)},
            {"samples", {{{"q", json::object()}, {"v", json::object()}, {"tau", json::object()},
                          {"base", baseJson(p, Q, v_o, w)}}}}};
    const json out = dynamics(kFreeBody, in, {"--floating"});
    ASSERT_FALSE(out.is_null());
    const json& s = out["samples"][0];
    EXPECT_EQ(s["qdd"], json::object());
    EXPECT_EQ(s["mass_matrix"], json::array());

    // Euler's equations about the CoM in body axes: Ic dw_B + w_B x Ic w_B = 0.
    const Vec3 wB = R.transpose() * w;
    const Vec3 dwB = B.Ic.llt().solve(Vec3(-wB.cross(B.Ic * wB)));
    const Vec3 dw = R * dwB;
    // The CoM moves with the gravity acceleration only; the origin is r = R c from it.
    const Vec3 r = R * B.c;
    const Vec3 a_o = g - dw.cross(r) - w.cross(w.cross(r));
    EXPECT_LT((vec3(s["base_acceleration"]["angular"]) - dw).norm(), 1e-12) << s["base_acceleration"].dump();
    EXPECT_LT((vec3(s["base_acceleration"]["linear"]) - a_o).norm(), 1e-12) << s["base_acceleration"].dump();

    const Vec3 vG = v_o + w.cross(r);
    const Mat3 IcW = R * B.Ic * R.transpose();
    EXPECT_LT((vec3(s["com"]) - (p + r)).norm(), 1e-14);
    EXPECT_LT((vec3(s["com_velocity"]) - vG).norm(), 1e-14);
    EXPECT_LT((vec3(s["linear_momentum"]) - B.m * vG).norm(), 1e-13);
    EXPECT_LT((vec3(s["angular_momentum_com"]) - IcW * w).norm(), 1e-13);
    EXPECT_NEAR(s["kinetic_energy"].get<double>(), 0.5 * B.m * vG.squaredNorm() + 0.5 * w.dot(IcW * w), 1e-13);
    EXPECT_NEAR(s["potential_energy"].get<double>(), -B.m * g.dot(p + r), 1e-13);
    EXPECT_LT((vec3(s["links"]["body"]["position"]) - p).norm(), 1e-15);
    EXPECT_LT((mat3(s["links"]["body"]["rotation"]) - R).norm(), 1e-15);
  }
}

TEST(CliDynamics, BaseVelocitiesAreInWorldAxes) {
  // With the joints at rest the robot moves rigidly with the base, so the
  // linear momentum is m (v_origin + w x (com - origin)), all in world axes.
  const Quat Q = Quat(Eigen::AngleAxisd(1.1, Vec3(0.3, -0.5, 0.8).normalized()));
  const Vec3 p(0.3, -0.2, 0.9), v_o(0.4, -0.1, 0.25), w(0.3, 0.7, -0.5);
  json s = {{"q", {{"ankle", 0.2}, {"knee", -0.4}}},
            {"v", {{"ankle", 0.0}, {"knee", 0.0}}},
            {"tau", {{"ankle", 0.0}, {"knee", 0.0}}},
            {"base", baseJson(p, Q, v_o, w)}};
  const json out = dynamics(kBundled, {{"samples", {s}}}, {"--floating"});
  ASSERT_FALSE(out.is_null());
  const json& r = out["samples"][0];
  const double m = out["model"]["mass"].get<double>();
  EXPECT_NEAR(m, 2.8, 1e-12);
  const Vec3 com = vec3(r["com"]);
  const Vec3 vG = v_o + w.cross(com - p);
  EXPECT_LT((vec3(r["linear_momentum"]) - m * vG).norm(), 1e-12) << r["linear_momentum"].dump();
  EXPECT_LT((vec3(r["com_velocity"]) - vG).norm(), 1e-12);
  // The root link frame is the base: at the given pose.
  EXPECT_LT((vec3(r["links"]["foot"]["position"]) - p).norm(), 1e-15);
  EXPECT_LT((mat3(r["links"]["foot"]["rotation"]) - Q.toRotationMatrix()).norm(), 1e-15);
  // Rigid motion: KE = 1/2 m |vG|^2 + 1/2 w . L_G.
  EXPECT_NEAR(r["kinetic_energy"].get<double>(),
              0.5 * m * vG.squaredNorm() + 0.5 * w.dot(vec3(r["angular_momentum_com"])), 1e-12);
}

TEST(CliDynamics, DefaultGravityOutputFileAndCompactForm) {
  json s = {{"q", {{"ankle", 0.3}, {"knee", 0.2}}},
            {"v", {{"ankle", -0.4}, {"knee", 0.9}}},
            {"tau", {{"ankle", 2.0}, {"knee", 0.1}}}};
  const json implicit_g = dynamics(kBundled, {{"samples", {s}}});
  const json explicit_g = dynamics(kBundled, {{"gravity", {0.0, 0.0, -9.81}}, {"samples", {s}}});
  ASSERT_FALSE(implicit_g.is_null());
  EXPECT_EQ(implicit_g, explicit_g);
  const json moon = dynamics(kBundled, {{"gravity", {0.0, 0.0, -1.62}}, {"samples", {s}}});
  EXPECT_NEAR(moon["samples"][0]["potential_energy"].get<double>(),
              implicit_g["samples"][0]["potential_energy"].get<double>() * 1.62 / 9.81, 1e-12);

  const std::string in = writeScratch("states.json", json{{"samples", {s}}}.dump());
  const std::string file = scratchFile("out.json");
  const CliRun to_file = runCli({"dynamics", kBundled, "--input", in, "--output", file});
  ASSERT_TRUE(to_file.exited);
  EXPECT_EQ(to_file.status, 0) << to_file.err;
  EXPECT_EQ(to_file.out, "");
  EXPECT_EQ(to_file.err, "");  // the bundled robot loads without warnings
  EXPECT_EQ(json::parse(readWhole(file)), implicit_g);
  const CliRun compact = runCli({"dynamics", kBundled, "-i", in, "--compact"});
  ASSERT_EQ(compact.status, 0) << compact.err;
  EXPECT_EQ(std::count(compact.out.begin(), compact.out.end(), '\n'), 1);
  EXPECT_EQ(json::parse(compact.out), implicit_g);
  // Full round-trip precision: the text reads back to the very same doubles.
  const CliRun pretty = runCli({"dynamics", kBundled, "-i", in});
  EXPECT_EQ(json::parse(pretty.out).dump(), json::parse(compact.out).dump());
}

TEST(CliDynamics, QuaternionSlightlyOffUnitIsNormalised) {
  const Quat Q = Quat(0.9, -0.1, 0.3, 0.2).normalized();
  const Vec3 p(0, 0, 0.4), v(0.1, 0.2, -0.1), w(-0.3, 0.1, 0.6);
  json unit = {{"q", {{"ankle", 0.1}, {"knee", 0.2}}},
               {"v", {{"ankle", 0.3}, {"knee", -0.2}}},
               {"tau", {{"ankle", 0.0}, {"knee", 0.0}}},
               {"base", baseJson(p, Q, v, w)}};
  json off = unit;
  const double k = 1.0 + 6e-7;  // norm off by 6e-7 < 1e-6
  off["base"]["quaternion_wxyz"] = {k * Q.w(), k * Q.x(), k * Q.y(), k * Q.z()};
  const json a = dynamics(kBundled, {{"samples", {unit}}}, {"--floating"});
  const json b = dynamics(kBundled, {{"samples", {off}}}, {"--floating"});
  ASSERT_FALSE(a.is_null());
  ASSERT_FALSE(b.is_null());
  const json &sa = a["samples"][0], &sb = b["samples"][0];
  EXPECT_LT((mat3(sa["links"]["upper"]["rotation"]) - mat3(sb["links"]["upper"]["rotation"])).norm(), 1e-14);
  EXPECT_LT((vec3(sa["base_acceleration"]["linear"]) - vec3(sb["base_acceleration"]["linear"])).norm(), 1e-12);
  EXPECT_NEAR(sa["qdd"]["knee"].get<double>(), sb["qdd"]["knee"].get<double>(), 1e-11);
}

TEST(CliDynamics, EmptySampleListGivesNoSamples) {
  const json out = dynamics(kPendulum, {{"samples", json::array()}});
  ASSERT_FALSE(out.is_null());
  EXPECT_EQ(out["samples"], json::array());
  EXPECT_EQ(out["model"]["joints"], json::array({"hinge"}));
}

// ---------------------------------------------------------------------------
// dynamics agrees with the library on the shared robots

double relErr(double a, double b) { return std::abs(a - b) / std::max(1.0, std::abs(b)); }

void compareWithLibrary(const std::string& path, bool floating) {
  SCOPED_TRACE(path + (floating ? " (floating)" : " (fixed)"));
  Model model = robots::loadUrdf(path, floating);
  const Vec3 g(0.3, -0.2, -9.7);
  model.gravity = g;
  std::mt19937_64 rng(floating ? 11 : 7);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const int nj = model.njoints;

  struct Expect {
    VecX q, v, tau;
    Vec3 vo_world, w_world;
  };
  std::vector<Expect> states;
  json in{{"gravity", vecJson(g)}, {"samples", json::array()}};
  for (int k = 0; k < 2; ++k) {
    Expect e;
    e.q = randomConfiguration(model, rng);
    e.v = randomVector(model.nv, rng);
    e.tau = randomVector(model.nv, rng, 5.0);
    VecX qj(nj), vj(nj), tj(nj);
    for (int j = 0; j < nj; ++j) {
      qj[j] = e.q[model.jointQ(j)];
      vj[j] = e.v[model.jointV(j)];
      tj[j] = e.tau[model.jointV(j)];
    }
    json s = sampleJson(model, qj, vj, tj);
    if (floating) {
      e.tau.head<6>().setZero();
      const Quat Q(e.q[3], e.q[4], e.q[5], e.q[6]);
      const Mat3 R = Q.toRotationMatrix();
      e.w_world = Vec3(U(rng), U(rng), U(rng));
      e.vo_world = Vec3(U(rng), U(rng), U(rng));
      e.v.segment<3>(0) = R.transpose() * e.w_world;
      e.v.segment<3>(3) = R.transpose() * e.vo_world;
      s["base"] = baseJson(e.q.head<3>(), Q, e.vo_world, e.w_world);
    }
    in["samples"].push_back(s);
    states.push_back(e);
  }
  const json out = dynamics(path, in, floating ? std::vector<std::string>{"--floating"} : std::vector<std::string>{});
  ASSERT_FALSE(out.is_null());
  ASSERT_EQ(out["samples"].size(), states.size());
  EXPECT_EQ(out["model"]["joints"].get<std::vector<std::string>>(), model.joint_names);
  EXPECT_NEAR(out["model"]["mass"].get<double>(), model.totalMass(), 1e-12 * model.totalMass());

  const std::vector<std::string> urdf_links = urdfLinkNames(path);
  Data d(model);
  for (std::size_t k = 0; k < states.size(); ++k) {
    const Expect& e = states[k];
    const json& s = out["samples"][k];
    const VecX ddq = aba(model, d, e.q, e.v, e.tau);
    double worst = 0.0;
    for (int j = 0; j < nj; ++j)
      worst = std::max(worst, relErr(s["qdd"][model.joint_names[j]].get<double>(), ddq[model.jointV(j)]));
    if (floating) {
      const Mat3 R = Quat(e.q[3], e.q[4], e.q[5], e.q[6]).normalized().toRotationMatrix();
      const Vec3 wB = e.v.segment<3>(0), vB = e.v.segment<3>(3);
      const Vec3 aw = R * ddq.segment<3>(0);
      const Vec3 al = R * (ddq.segment<3>(3) + wB.cross(vB));
      for (int i = 0; i < 3; ++i) {
        worst = std::max(worst, relErr(s["base_acceleration"]["angular"][i].get<double>(), aw[i]));
        worst = std::max(worst, relErr(s["base_acceleration"]["linear"][i].get<double>(), al[i]));
      }
    } else {
      const VecX b = nonLinearEffects(model, d, e.q, e.v);
      for (int j = 0; j < nj; ++j)
        worst = std::max(worst, relErr(s["bias"][model.joint_names[j]].get<double>(), b[model.jointV(j)]));
    }
    const MatX M = crba(model, d, e.q);
    const json& MJ = s["mass_matrix"];
    ASSERT_EQ(static_cast<int>(MJ.size()), nj);
    for (int a = 0; a < nj; ++a) {
      ASSERT_EQ(static_cast<int>(MJ[a].size()), nj);
      for (int b = 0; b < nj; ++b)
        worst = std::max(worst, relErr(MJ[a][b].get<double>(), M(model.jointV(a), model.jointV(b))));
    }
    worst = std::max(worst, relErr(s["kinetic_energy"].get<double>(), kineticEnergy(model, d, e.q, e.v)));
    worst = std::max(worst, relErr(s["potential_energy"].get<double>(), potentialEnergy(model, d, e.q)));
    forwardKinematics(model, d, e.q, e.v);
    updateFramePlacements(model, d);
    for (int i = 0; i < 3; ++i) {
      worst = std::max(worst, relErr(s["com"][i].get<double>(), d.com[i]));
      worst = std::max(worst, relErr(s["com_velocity"][i].get<double>(), d.vcom[i]));
      worst = std::max(worst, relErr(s["linear_momentum"][i].get<double>(), d.hg.lin()[i]));
      worst = std::max(worst, relErr(s["angular_momentum_com"][i].get<double>(), d.hg.ang()[i]));
    }
    int nlinks = 0;
    for (std::size_t f = 0; f < model.frames.size(); ++f) {
      if (model.frames[f].kind != Frame::Kind::Link) continue;
      ++nlinks;
      const json& L = s["links"][model.frames[f].name];
      const Vec3 p = vec3(L["position"]);
      const Mat3 R = mat3(L["rotation"]);
      worst = std::max(worst, (p - d.oMf[f].p).norm() / std::max(1.0, d.oMf[f].p.norm()));
      worst = std::max(worst, (R - d.oMf[f].R).norm());
    }
    EXPECT_EQ(static_cast<int>(s["links"].size()), nlinks);
    EXPECT_EQ(nlinks, static_cast<int>(urdf_links.size()));
    EXPECT_LT(worst, 1e-9) << "sample " << k;
  }
}

TEST(CliDynamics, AgreesWithTheLibraryOnSharedRobots) {
  FULCRUM_SKIP_WITHOUT_SHARED();
  for (const std::string& path : sharedUrdfs()) {
    compareWithLibrary(path, false);
    compareWithLibrary(path, true);
  }
}

// ---------------------------------------------------------------------------
// demo and usage

std::string g6(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

TEST(CliDemo, PrintsInfoAndDynamicsOfTheBundledRobot) {
  const CliRun r = runCli({"demo"});
  ASSERT_TRUE(r.exited);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");
  for (const char* s : {"pendulum_foot (fixed base)", "mass 2.8 kg", "height 0.52 m", "ankle", "knee",
                        "mass matrix", "kinetic energy", "potential energy"})
    EXPECT_NE(r.out.find(s), std::string::npos) << "missing '" << s << "' in\n" << r.out;
  // Its numbers are those of `dynamics` for the same state (q = (0.1, -0.3), v = (0.5, -1), tau = 0).
  const json out = dynamics(kBundled, {{"samples",
                                        {{{"q", {{"ankle", 0.1}, {"knee", -0.3}}},
                                          {"v", {{"ankle", 0.5}, {"knee", -1.0}}},
                                          {"tau", {{"ankle", 0.0}, {"knee", 0.0}}}}}}});
  ASSERT_FALSE(out.is_null());
  const json& s = out["samples"][0];
  for (const double x : {s["qdd"]["ankle"].get<double>(), s["qdd"]["knee"].get<double>(),
                         s["bias"]["ankle"].get<double>(), s["mass_matrix"][0][1].get<double>(),
                         s["kinetic_energy"].get<double>(), s["potential_energy"].get<double>()})
    EXPECT_NE(r.out.find(g6(x)), std::string::npos) << g6(x) << " not in\n" << r.out;
  EXPECT_LT(std::count(r.out.begin(), r.out.end(), '\n'), 30);  // short
}

TEST(CliUsage, HelpAndVersion) {
  const CliRun help = runCli({"--help"});
  ASSERT_TRUE(help.exited);
  EXPECT_EQ(help.status, 0);
  for (const char* s : {"info", "dynamics", "demo"}) EXPECT_NE(help.out.find(s), std::string::npos) << s;
  const CliRun dyn_help = runCli({"dynamics", "--help"});
  EXPECT_EQ(dyn_help.status, 0);
  for (const char* s : {"--input", "--output", "--floating"}) EXPECT_NE(dyn_help.out.find(s), std::string::npos) << s;
  const CliRun version = runCli({"--version"});
  EXPECT_EQ(version.status, 0);
  EXPECT_NE(version.out.find(kVersion), std::string::npos) << version.out;
}

}  // namespace
}  // namespace fulcrum::test
