// robot.collisions in scenarios (docs/contact.md, "Collision geometry"): the
// keys and their errors, and the public G1 left to fall passively: without
// its collision geometry it sinks through the floor, with it the floor holds
// it. The G1 tests skip (GTEST_SKIP, reported as skipped) when ../shared is
// absent.
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>

#include "fulcrum/scenario/scenario.h"

namespace fulcrum::test {
namespace {

namespace fs = std::filesystem;
using scenario::ScenarioError;
using scenario::ScenarioSpec;

const std::string kShared = FULCRUM_SHARED_ROBOTS;
const std::string kG1 = kShared + "/g1/g1_29dof_rev_1_0.urdf";

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("fulcrum_collision_scenario_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d / name;
}

ScenarioSpec loadText(const std::string& name, const std::string& yaml) {
  const fs::path p = scratch(name);
  std::ofstream(p) << yaml;
  return scenario::loadScenario(p.string());
}

std::string errorOf(const std::string& yaml) {
  try {
    loadText("bad.yaml", yaml);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "(no error)";
}

// The G1 on its ankle-roll links' soles, settled onto the floor, passive (no
// actuators: every joint free), for `duration` seconds.
std::string g1Fall(bool collisions, double duration, const std::string& dt = "0.00025") {
  return "name: g1_fall\n"
         "robot: {urdf: " + kG1 + ", floating: true, collisions: " + (collisions ? "true" : "false") + "}\n" +
         "physics: {dt: " + dt + ", duration: " + std::to_string(duration) + "}\n"
         "contact:\n"
         "  soles:\n"
         "    - {frame: left_ankle_roll_link, length: 0.2, width: 0.1}\n"
         "    - {frame: right_ankle_roll_link, length: 0.2, width: 0.1}\n"
         "initial: {settle: true}\n";
}

TEST(CollisionScenario, KeysAreReadWithTheirDefaults) {
  const std::string urdf = std::string(FULCRUM_SOURCE_DIR) + "/robots/models/pendulum_foot.urdf";
  const ScenarioSpec off = loadText("off.yaml", "robot: {urdf: " + urdf + "}\n");
  EXPECT_FALSE(off.collisions);
  EXPECT_EQ(off.geometry_params.stiffness, scenario::defaultGeometryParams().stiffness);
  const ScenarioSpec on = loadText("on.yaml", "robot: {urdf: " + urdf + ", collisions: true}\n"
                                              "contact:\n"
                                              "  geometry:\n"
                                              "    stiffness: 5.0e4\n"
                                              "    friction: 0.6\n"
                                              "    links:\n"
                                              "      upper: {damping: 50}\n"
                                              "      foot: {friction: 1.1}\n");
  EXPECT_TRUE(on.collisions);
  EXPECT_EQ(on.geometry_params.stiffness, 5.0e4);
  EXPECT_EQ(on.geometry_params.friction, 0.6);
  EXPECT_EQ(on.geometry_params.damping, scenario::defaultGeometryParams().damping);
  ASSERT_EQ(on.geometry_link_params.size(), 2u);
  // Sorted by link name; each link's missing values are the scenario's.
  EXPECT_EQ(on.geometry_link_params[0].first, "foot");
  EXPECT_EQ(on.geometry_link_params[0].second.friction, 1.1);
  EXPECT_EQ(on.geometry_link_params[0].second.stiffness, 5.0e4);
  EXPECT_EQ(on.geometry_link_params[1].first, "upper");
  EXPECT_EQ(on.geometry_link_params[1].second.damping, 50.0);
  EXPECT_EQ(on.geometry_link_params[1].second.friction, 0.6);
}

TEST(CollisionScenario, BadKeysAreOneLineNamingTheKey) {
  const std::string urdf = std::string(FULCRUM_SOURCE_DIR) + "/robots/models/pendulum_foot.urdf";
  const std::string robot = "robot: {urdf: " + urdf + ", collisions: true}\n";
  EXPECT_NE(errorOf(robot + "contact: {geometry: {stiffness: 0}}\n").find("contact.geometry.stiffness"), std::string::npos);
  EXPECT_NE(errorOf(robot + "contact: {geometry: {stifness: 1}}\n").find("contact.geometry.stifness"), std::string::npos);
  EXPECT_NE(errorOf(robot + "contact: {geometry: {links: {foot: {friction: -1}}}}\n")
                .find("contact.geometry.links.foot.friction"),
            std::string::npos);
  EXPECT_NE(errorOf(robot + "contact: {geometry: [1, 2]}\n").find("contact.geometry: expected a mapping"), std::string::npos);
  EXPECT_NE(errorOf("robot: {urdf: " + urdf + ", collisions: maybe}\n").find("robot.collisions"), std::string::npos);
  // An unknown link is refused when the runner resolves the model.
  const ScenarioSpec s = loadText("nolink.yaml", robot + "contact: {geometry: {links: {hand: {friction: 1}}}}\n");
  try {
    scenario::Runner r(s);
    ADD_FAILURE() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("contact.geometry.links.hand: unknown link 'hand'"), std::string::npos) << e.what();
  }
}

// The lowest z of the pelvis (the floating base) over a run, and how it ended.
struct Fall {
  double min_base_z = 1e9;
  double max_depth = 0.0;  // of any geometry slot, over the run
  bool diverged = false;
  int touching_geometries = 0;
};

Fall fall(const ScenarioSpec& spec) {
  scenario::Runner r(spec);
  Fall f;
  for (long i = 0; i < spec.steps; ++i) {
    if (r.step() != sim::StepStatus::Ok) {
      f.diverged = true;
      break;
    }
    f.min_base_z = std::min(f.min_base_z, r.world().state().q[2]);
    for (std::size_t g = 0; g < r.world().contact().geometries().size(); ++g)
      f.max_depth = std::max(f.max_depth, r.world().geometryTouch(static_cast<int>(g)).depth);
  }
  for (std::size_t g = 0; g < r.world().contact().geometries().size(); ++g)
    f.touching_geometries += r.world().geometryTouch(static_cast<int>(g)).slots > 0;
  return f;
}

TEST(CollisionScenario, G1FallsThroughTheFloorWithoutItsCollisionsAndNotWithThem) {
  if (!fs::exists(kG1)) {
    if (const char* ci = std::getenv("CI"); ci && std::string(ci) == "true" && fs::exists(kShared))
      FAIL() << kG1 << " is absent";
    GTEST_SKIP() << kG1 << " is absent (../shared/robots)";
  }
  const ScenarioSpec soles_only = loadText("g1_soles.yaml", g1Fall(false, 1.5));
  const Fall a = fall(soles_only);
  // Soles only: the pelvis goes below the floor (or the run diverges first).
  EXPECT_TRUE(a.diverged || a.min_base_z < -0.1) << "min pelvis z " << a.min_base_z;
  // With its collision geometry (the default contact.geometry) the floor holds
  // it, at dt = 0.25 ms and at 0.5 ms: no divergence, the pelvis (its origin,
  // inside the pelvis hull) stays above the floor, no slot sinks deeper than
  // 2 cm (measured: 1.26 and 1.40 cm), and links beside the feet touch it.
  for (const char* dt : {"0.00025", "0.0005"}) {
    SCOPED_TRACE(dt);
    const Fall b = fall(loadText("g1_whole.yaml", g1Fall(true, 3.0, dt)));
    EXPECT_FALSE(b.diverged);
    EXPECT_GT(b.min_base_z, 0.0) << "min pelvis z " << b.min_base_z;
    EXPECT_LT(b.max_depth, 0.02);
    EXPECT_GT(b.touching_geometries, 5);
  }
}

}  // namespace
}  // namespace fulcrum::test
