// The paper's experiments as shipped in scenarios/ (docs/paper-reproduction.md),
// run through `fulcrum run` at their full length, and their qualitative results
// asserted on summary.json's metrics:
//  - moving floor (Figs. 9-11): the 2DOF contact-torque error several times
//    below the 1DOF one; no foot lift with 2DOF, some with 1DOF;
//  - zero desired torque (Fig. 12): the 2DOF ZMP offset a small fraction of the
//    1DOF one over the same part of the fall;
//  - the humanoid experiments (Figs. 14, 15) and the two beyond the paper (a push
//    on one leg, the tilting floor): no fall, the CoG inside the support
//    polygon throughout;
// and determinism: two runs of a scenario give the same state hash, and the
// log replays identically.
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_run.h"

namespace {

using fulcrum::test::CliRun;
using fulcrum::test::runCli;
using fulcrum::test::scratchFile;

const std::string kScenarios = std::string(FULCRUM_SOURCE_DIR) + "/scenarios/";

// Runs scenarios/<name>.yaml into a scratch folder; returns its summary.json.
nlohmann::json run(const std::string& name, const std::string& tag = "") {
  const std::string out = scratchFile("paper_" + name + tag);
  const CliRun r = runCli({"run", kScenarios + name + ".yaml", "--out", out, "--quiet"});
  EXPECT_TRUE(r.exited && r.status == 0) << name << ": " << r.err;
  std::ifstream in(out + "/summary.json");
  if (!in) {
    ADD_FAILURE() << name << ": no summary.json";
    return nlohmann::json::object();
  }
  nlohmann::json s = nlohmann::json::parse(in);
  s["out_dir"] = out;
  return s;
}

double metric(const nlohmann::json& s, const char* k) { return s.at("metrics").at(k).get<double>(); }

TEST(PaperScenarios, MovingFloorTwoDofRealisesTheTorqueAndKeepsTheFootDown) {
  const nlohmann::json one = run("pendulum_moving_floor_1dof"), two = run("pendulum_moving_floor_2dof");
  EXPECT_EQ(two.at("duration_s").get<double>(), 5.0);
  EXPECT_FALSE(two.at("fell").get<bool>());
  EXPECT_EQ(metric(two, "foot_lift_time_s"), 0.0);
  EXPECT_GT(metric(one, "foot_lift_time_s"), 0.5);  // 1DOF: lifts at times (measured 3.08 s)
  EXPECT_GT(metric(one, "torque_rms_error"), 3.0 * metric(two, "torque_rms_error"));  // measured 5.48 vs 1.47 N m
  EXPECT_LT(metric(two, "zmp_max_offset_m"), 0.04);  // inside the 50 mm half-sole with margin
}

TEST(PaperScenarios, ZeroTorqueFallKeepsTheZmpNearTheCentreWithTwoDof) {
  const nlohmann::json one = run("pendulum_free_fall_1dof"), two = run("pendulum_free_fall_2dof");
  // Both fall (that is the experiment); the metrics cover the fall up to a 10 deg CoG lean.
  EXPECT_GT(two.at("metrics").at("window_end_s").get<double>(), 0.2);
  EXPECT_GT(one.at("metrics").at("window_end_s").get<double>(), 0.2);
  EXPECT_LT(metric(two, "zmp_max_offset_m"), 0.3 * metric(one, "zmp_max_offset_m"));  // measured 5.2 vs 23.8 mm
  EXPECT_LT(metric(two, "zmp_max_offset_m"), 0.01);
  EXPECT_LT(metric(two, "torque_rms_error"), 0.3 * metric(one, "torque_rms_error"));  // the desired torque is 0
  EXPECT_EQ(metric(two, "foot_lift_time_s"), 0.0);
}

TEST(PaperScenarios, HumanoidExperimentsStayUpWithTheCogOverTheSupport) {
  for (const char* name : {"humanoid_sit_pick_stand", "humanoid_kick", "humanoid_push_one_leg", "humanoid_tilting_floor"}) {
    SCOPED_TRACE(name);
    const nlohmann::json s = run(name);
    EXPECT_EQ(s.at("metrics_kind"), "humanoid");
    EXPECT_FALSE(s.at("fell").get<bool>());
    EXPECT_TRUE(s.at("com_inside_support").get<bool>());
    EXPECT_EQ(s.at("duration_s").get<double>(), s.at("planned_duration_s").get<double>());
  }
  // It did sit: the pelvis went from 0.32 m to below 0.17 m.
  EXPECT_LT(metric(run("humanoid_sit_pick_stand", "_again"), "min_base_height_m"), 0.17);
}

TEST(PaperScenarios, RunsAreDeterministicAndReplayIdentically) {
  for (const char* name : {"humanoid_kick", "humanoid_push_one_leg"}) {
    SCOPED_TRACE(name);
    const nlohmann::json a = run(name, "_a"), b = run(name, "_b");
    EXPECT_EQ(a.at("state_hash"), b.at("state_hash"));
    EXPECT_EQ(a.at("run_hash"), b.at("run_hash"));
    const CliRun r = runCli({"replay", a.at("out_dir").get<std::string>() + "/run.flog"});
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.out.rfind("identical", 0), 0u) << r.out;
  }
}

}  // namespace
