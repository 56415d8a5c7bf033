// YAML scenarios and `fulcrum run` (docs/scenarios.md): the loader's errors,
// the outputs, determinism, replay of the run's log, and the metrics on cases
// with a known answer.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "alloc_counter.h"
#include "cli_run.h"
#include "fulcrum/io/log.h"
#include "fulcrum/sim/world.h"
#include "fulcrum/scenario/scenario.h"

namespace fs = std::filesystem;
using fulcrum::test::CliRun;
using fulcrum::test::runCli;
using fulcrum::test::scratchFile;

namespace {

const std::string kData = std::string(FULCRUM_TEST_DATA) + "/scenarios/";
const std::string kScenarios = std::string(FULCRUM_SOURCE_DIR) + "/scenarios/";

nlohmann::json readJson(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

// signals.csv as columns by name.
struct Csv {
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;
  int col(const std::string& n) const {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == n) return static_cast<int>(i);
    ADD_FAILURE() << "no column " << n;
    return 0;
  }
  double at(std::size_t row, const std::string& n) const { return rows.at(row).at(col(n)); }
};

Csv readCsv(const std::string& path) {
  Csv c;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::stringstream h(line);
  for (std::string item; std::getline(h, item, ',');) c.names.push_back(item);
  while (std::getline(in, line)) {
    std::vector<double> r;
    std::stringstream s(line);
    for (std::string item; std::getline(s, item, ',');) r.push_back(std::stod(item));
    EXPECT_EQ(r.size(), c.names.size()) << line;
    c.rows.push_back(r);
  }
  return c;
}

CliRun runScenario(const std::string& file, const std::string& out, const std::vector<std::string>& extra = {}) {
  std::vector<std::string> args{"run", file, "--out", out, "--quiet"};
  args.insert(args.end(), extra.begin(), extra.end());
  CliRun r = runCli(args);
  EXPECT_TRUE(r.exited && r.status == 0) << file << ": " << r.err;
  return r;
}

}  // namespace

// ---- loader errors: each bad fixture, the message it must give ---------------

TEST(ScenarioErrors, BadFilesNameFileAndKey) {
  const std::vector<std::pair<std::string, std::string>> cases{
      {"bad_kind.yaml", "bad_kind.yaml: controller.balance.kind: expected '1dof' or '2dof', got '3dof' (line 11)"},
      {"bad_unknown_key.yaml", "bad_unknown_key.yaml: physics.dtt: unknown key"},
      {"bad_dt.yaml", "bad_dt.yaml: physics.dt: expected a number > 0, got -1"},
      {"bad_grid.yaml", "bad_grid.yaml: contact.soles[0].grid[0]: expected an integer in 2..64, got 1"},
      {"bad_angle.yaml", "bad_angle.yaml: initial.joints.hip: expected an angle (radians, or '<number> deg'), got 'abc'"},
      {"bad_support_sole.yaml", "bad_support_sole.yaml: controller.balance.support[0].sole: unknown sole 'foot'"},
      {"bad_transfer_function.yaml", "bad_transfer_function.yaml: controller.balance.CB: bad transfer function 'pi:1'"},
      {"bad_syntax.yaml", "bad_syntax.yaml: invalid YAML"},
      {"bad_missing_robot.yaml", "bad_missing_robot.yaml: robot: missing"},
      {"bad_signal.yaml", "bad_signal.yaml: outputs.signals[1]: expected one of torque, zmp"},
      {"bad_bool.yaml", "bad_bool.yaml: physics.implicit_servo_damping: expected true or false, got 'maybe'"},
      {"bad_ground_key.yaml", "bad_ground_key.yaml: ground.frequncy_hz: unknown key"},
      {"bad_push_force.yaml", "bad_push_force.yaml: pushes[0].force: expected a list of 3 numbers"},
      {"bad_duplicate_key.yaml", "bad_duplicate_key.yaml: physics: key given twice (line 3)"},
      {"bad_metrics_kind.yaml", "bad_metrics_kind.yaml: metrics.kind: expected 'auto', 'pendulum' or 'humanoid', got 'robot'"},
  };
  for (const auto& [file, expected] : cases) {
    try {
      fulcrum::scenario::loadScenario(kData + file);
      ADD_FAILURE() << file << ": no error";
    } catch (const fulcrum::scenario::ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << file << ": got '" << e.what() << "'";
    }
  }
}

// Defaults and units as docs/scenarios.md gives them.
TEST(ScenarioParse, DefaultsAndAngleUnits) {
  const fulcrum::scenario::ScenarioSpec s = fulcrum::scenario::parseScenarioText(
      "robot: {urdf: r.urdf}\n"
      "physics: {dt: 0.0005, control_rate_hz: 500}\n"
      "initial: {joints: {a: 0.25, b: \"90 deg\", c: \"-45deg\"}}\n"
      "motion: {keyframes: [{t: 1, joints: {a: \"180 deg\"}}]}\n",
      "t.yaml", "/some/dir");
  EXPECT_EQ(s.name, "t");
  EXPECT_EQ(s.model_path, "/some/dir/r.urdf");
  EXPECT_TRUE(s.floating);
  EXPECT_EQ(s.config.control_every, 4);  // 1 / (500 Hz x 0.5 ms)
  EXPECT_DOUBLE_EQ(s.duration, 5.0);
  EXPECT_EQ(s.steps, 10000);
  ASSERT_EQ(s.q0.size(), 3u);
  EXPECT_EQ(s.q0[0].second, 0.25);
  EXPECT_DOUBLE_EQ(s.q0[1].second, M_PI / 2);
  EXPECT_DOUBLE_EQ(s.q0[2].second, -M_PI / 4);
  ASSERT_TRUE(s.motion.has_value());
  EXPECT_DOUBLE_EQ(s.motion->keyframes[0].angles[0].angle, M_PI);
  EXPECT_EQ(s.motion->interpolation, fulcrum::control::Interpolation::MinimumJerk);
  EXPECT_FALSE(s.balance.has_value());
  EXPECT_EQ(s.ground.kind, fulcrum::scenario::GroundSpec::Kind::Static);
  EXPECT_EQ(s.outputs.signals.size(), 7u);
  EXPECT_EQ(s.fell.com_height_fraction, 0.5);
  EXPECT_EQ(s.fell.max_airborne_s, 0.2);
  EXPECT_TRUE(s.commands.empty());
  EXPECT_FALSE(s.base.has_value());
  EXPECT_EQ(s.config.max_velocity, 1e3);
  EXPECT_EQ(s.config.zmp_min_force, 1.0);
  EXPECT_FALSE(s.config.noise.any());
}

// The keys the low-level scenarios need: explicit actuator commands, scripted
// command changes, sensors, the divergence guard, the base as a quaternion.
TEST(ScenarioParse, CommandsSensorsGuardAndQuaternionBase) {
  const fulcrum::scenario::ScenarioSpec s = fulcrum::scenario::parseScenarioText(
      "robot: {urdf: r.urdf}\n"
      "physics: {dt: 0.001, duration: 0.25, max_velocity: 50, max_position: 20}\n"
      "sensors: {zmp_min_force: 2.5, noise: {encoder_position: 0.001, gyro: 0.01, force: 0.5, seed: 7}}\n"
      "actuators:\n  joints:\n    knee: {mode: position, command: 0.3, rate: 0.1}\n    ankle: {mode: torque}\n"
      "commands: [{t: 0.1, joint: knee, value: -0.2}, {t: 0.05, joint: ankle, value: 1, rate: 2}]\n"
      "initial: {base: {position: [0, 0, 1], quaternion_wxyz: [0, 0, 0, 1]}}\n",
      "c.yaml", "/d");
  EXPECT_EQ(s.steps, 250);
  EXPECT_EQ(s.config.max_velocity, 50.0);
  EXPECT_EQ(s.config.max_position, 20.0);
  EXPECT_EQ(s.config.zmp_min_force, 2.5);
  EXPECT_EQ(s.config.noise.encoder_position, 0.001);
  EXPECT_EQ(s.config.noise.encoder_velocity, 0.0);
  EXPECT_EQ(s.config.noise.gyro, 0.01);
  EXPECT_EQ(s.config.noise.force, 0.5);
  EXPECT_EQ(s.config.noise.seed, 7u);
  ASSERT_EQ(s.listed_actuators.size(), 2u);
  EXPECT_TRUE(s.listed_actuators[0].has_command);
  EXPECT_EQ(s.listed_actuators[0].command, 0.3);
  EXPECT_EQ(s.listed_actuators[0].rate, 0.1);
  EXPECT_FALSE(s.listed_actuators[1].has_command);
  ASSERT_EQ(s.commands.size(), 2u);
  EXPECT_EQ(s.commands[1].joint, "ankle");
  EXPECT_EQ(s.commands[1].rate, 2.0);
  ASSERT_TRUE(s.base.has_value());
  EXPECT_EQ(s.base->orientation.z(), 1.0);
  // Errors of the new keys name the key.
  auto error = [](const std::string& text) {
    try {
      fulcrum::scenario::parseScenarioText(text, "e.yaml", "/d");
    } catch (const fulcrum::scenario::ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error("robot: {urdf: r.urdf}\ncommands: [{t: 0.1, joint: knee, value: 1}]\n").find(
                "e.yaml: commands[0].joint: joint 'knee' has no actuator"),
            std::string::npos);
  EXPECT_NE(error("robot: {urdf: r.urdf}\nsensors: {noise: {gyro: -1}}\n").find("e.yaml: sensors.noise.gyro: expected a number >= 0"),
            std::string::npos);
  EXPECT_NE(error("robot: {urdf: r.urdf}\ninitial: {base: {quaternion_wxyz: [1, 0, 0, 0.1]}}\n")
                .find("e.yaml: initial.base.quaternion_wxyz: norm"),
            std::string::npos);
  EXPECT_NE(error("robot: {urdf: r.urdf}\nactuators: {joints: {knee: {rate: 1}}}\n").find("actuators.joints.knee.rate: needs a command"),
            std::string::npos);
  EXPECT_NE(error("robot: {urdf: r.urdf}\nphysics: {dt: 0.001, duration: 2e6}\n").find("physics.duration: needs more than 1e9 steps"),
            std::string::npos);
}

// One step-count rule: the first step at or after a time, a quotient within
// 1e-9 of a whole number counting as that number.
TEST(ScenarioParse, StepsForRoundsUpButToleratesFloatingPointNoise) {
  using fulcrum::scenario::stepsFor;
  EXPECT_EQ(stepsFor(0.5, 0.00025), 2000);
  EXPECT_EQ(stepsFor(0.3, 0.00025), 1200);   // 0.3 / 0.00025 = 1199.9999999999998
  EXPECT_EQ(stepsFor(1.1, 0.1), 11);         // 11.000000000000002
  EXPECT_EQ(stepsFor(0.00026, 0.00025), 2);  // not a multiple: rounds up (covers the time)
  EXPECT_EQ(stepsFor(0.000374, 0.00025), 2); // lround would give 1
  EXPECT_EQ(stepsFor(0.0, 0.001), 0);
  EXPECT_EQ(stepsFor(-1.0, 0.001), -1);
  EXPECT_EQ(stepsFor(1e7, 0.001), -1);       // beyond 1e9 steps
  fulcrum::scenario::ScenarioSpec s = fulcrum::scenario::parseScenarioText("robot: {urdf: r.urdf}\nphysics: {dt: 0.001}\n", "s.yaml", "/d");
  fulcrum::scenario::setDuration(s, 0.0105);
  EXPECT_EQ(s.steps, 11);  // at least the duration asked for
}

// Scripted commands reach the world at the first controller update at or
// after their time; a constant command replaces the position hold.
TEST(ScenarioRun, ScriptedCommandsTakeEffectAtTheFirstUpdateAtOrAfterTheirTime) {
  const fulcrum::scenario::ScenarioSpec spec = fulcrum::scenario::loadScenario(std::string(FULCRUM_TEST_DATA) + "/sim/stand.yaml");
  fulcrum::scenario::Runner r(spec);
  const int knee = r.world().actuatorIndex("knee");
  ASSERT_GE(knee, 0);
  // t = 0.3 s is step 1200, a controller update (control_every 4).
  while (r.stepCount() < 1200) {
    ASSERT_EQ(r.step(), fulcrum::sim::StepStatus::Ok);
    ASSERT_EQ(r.world().commands().value[knee], 0.0) << "step " << r.stepCount();
  }
  ASSERT_EQ(r.step(), fulcrum::sim::StepStatus::Ok);
  EXPECT_EQ(r.world().commands().value[knee], 0.05);
  // The push: 0.5 N at the top during steps [800, 1000).
  r.reset();
  EXPECT_EQ(r.stepCount(), 0);
  int pushed = 0;
  while (r.stepCount() < r.plannedSteps()) {
    const long k = r.stepCount();
    ASSERT_EQ(r.step(), fulcrum::sim::StepStatus::Ok);
    const bool on = r.lastExternal().at(0).lin().x() == 0.5;
    EXPECT_EQ(on, k >= 800 && k < 1000) << "step " << k;
    pushed += on;
  }
  EXPECT_EQ(pushed, 200);
}

// Runner::run is the one step loop: observers see every step once, in order,
// and the run stops on a divergence with the world's message.
TEST(ScenarioRun, ObserversSeeEveryStepAndTheDivergence) {
  struct Counter : fulcrum::scenario::RunObserver {
    long starts = 0, before = 0, after = 0, last = -1;
    std::string error = "unset";
    void onStart(const fulcrum::scenario::Runner& r) override { starts += 1 + 0 * r.stepCount(); }
    void beforeStep(const fulcrum::scenario::Runner& r) override {
      EXPECT_EQ(r.stepCount(), after);
      ++before;
    }
    void onStep(const fulcrum::scenario::Runner& r) override {
      ++after;
      EXPECT_EQ(r.stepCount(), after);
      last = r.stepCount();
    }
    void onFinish(const fulcrum::scenario::Runner&, const std::string& e) override { error = e; }
  };
  {
    fulcrum::scenario::Runner r(fulcrum::scenario::loadScenario(std::string(FULCRUM_TEST_DATA) + "/sim/tilting_rk4.yaml"));
    Counter c;
    EXPECT_EQ(r.run({&c}), fulcrum::sim::StepStatus::Ok);
    EXPECT_EQ(c.starts, 1);
    EXPECT_EQ(c.before, 1200);
    EXPECT_EQ(c.after, 1200);
    EXPECT_EQ(c.error, "");
  }
  {
    fulcrum::scenario::Runner r(fulcrum::scenario::loadScenario(std::string(FULCRUM_TEST_DATA) + "/sim/diverge.yaml"));
    Counter c;
    EXPECT_EQ(r.run({&c}), fulcrum::sim::StepStatus::Diverged);
    EXPECT_EQ(c.before, c.after + 1);  // the diverging step was tried, not observed
    EXPECT_LT(c.after, 100);
    EXPECT_EQ(c.error.rfind("simulation diverged at step " + std::to_string(c.after + 1) + ",", 0), 0u) << c.error;
    EXPECT_EQ(c.error, r.lastError());
  }
}

// Errors found when the world is built (names resolved against the model).
TEST(ScenarioErrors, ModelNamesAreCheckedWhenBuilding) {
  const std::vector<std::pair<std::string, std::string>> cases{
      {"bad_unknown_joint.yaml", "bad_unknown_joint.yaml: actuators.joints.knee: unknown joint 'knee'"},
      {"bad_motion_velocity_joint.yaml", "bad_motion_velocity_joint.yaml: motion: "},
      {"bad_sensor_frame.yaml", "bad_sensor_frame.yaml: contact.soles[0].sensor_frame: unknown frame 'nope'"},
  };
  for (const auto& [file, expected] : cases) {
    const fulcrum::scenario::ScenarioSpec spec = fulcrum::scenario::loadScenario(kData + file);
    try {
      fulcrum::scenario::Runner r(spec);
      ADD_FAILURE() << file << ": no error";
    } catch (const fulcrum::scenario::ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << file << ": got '" << e.what() << "'";
    }
  }
}

TEST(ScenarioErrors, CliPrintsOneLineAndExitsOne) {
  const CliRun r = runCli({"run", kData + "bad_kind.yaml", "--out", scratchFile("bad")});
  ASSERT_TRUE(r.exited);
  EXPECT_EQ(r.status, 1);
  ASSERT_EQ(r.errLines().size(), 1u) << r.err;
  EXPECT_EQ(r.errLines()[0].rfind("fulcrum: error: bad_kind.yaml: controller.balance.kind: ", 0), 0u) << r.err;
  const CliRun missing = runCli({"run", kData + "no_such.yaml"});
  EXPECT_TRUE(missing.exited && missing.status == 1) << missing.err;
  EXPECT_NE(missing.err.find("no_such.yaml: cannot open scenario: no such file"), std::string::npos) << missing.err;
  const CliRun usage = runCli({"run"});
  EXPECT_TRUE(usage.exited && usage.status == 2) << usage.err;
  const CliRun negative = runCli({"run", kData + "pendulum_stand.yaml", "--duration", "-1"});
  EXPECT_TRUE(negative.exited && negative.status == 2) << negative.err;
}

// ---- outputs, determinism, replay -----------------------------------------------

TEST(ScenarioRun, WritesAllOutputsWithSaneSummary) {
  const std::string out = scratchFile("moving2dof");
  runScenario(kScenarios + "pendulum_moving_floor_2dof.yaml", out, {"--duration", "0.5"});
  for (const char* f : {"run.flog", "signals.csv", "sticks.csv", "summary.json"})
    EXPECT_TRUE(fs::is_regular_file(fs::path(out) / f)) << f;
  for (const auto& e : fs::directory_iterator(out)) EXPECT_NE(e.path().extension(), ".tmp") << e.path();

  const nlohmann::json s = readJson(out + "/summary.json");
  for (const char* k : {"fell", "duration_s", "steps", "state_hash", "wall_time_s", "torque_rms_error", "foot_lift_time_s",
                        "zmp_max_offset_m", "metrics"})
    EXPECT_TRUE(s.contains(k)) << k;
  EXPECT_TRUE(s["fell"].is_boolean());
  EXPECT_DOUBLE_EQ(s["duration_s"].get<double>(), 0.5);
  EXPECT_EQ(s["steps"].get<long>(), 2000);  // 0.5 s / 0.25 ms
  EXPECT_EQ(s["controller_ticks"].get<long>(), 500);
  EXPECT_TRUE(std::regex_match(s["state_hash"].get<std::string>(), std::regex("0x[0-9a-f]{16}")));
  EXPECT_GT(s["wall_time_s"].get<double>(), 0.0);
  EXPECT_EQ(s["metrics_kind"], "pendulum");
  EXPECT_GE(s["torque_rms_error"].get<double>(), 0.0);
  EXPECT_GE(s["foot_lift_time_s"].get<double>(), 0.0);
  EXPECT_LE(s["foot_lift_time_s"].get<double>(), 0.5);
  // A ZMP is inside the sole: at most the half-diagonal of 0.10 x 0.05 m.
  EXPECT_LE(s["zmp_max_offset_m"].get<double>(), std::hypot(0.05, 0.025) + 1e-9);
  // signals.csv: one row per controller tick, the floor angle of the scenario.
  const Csv c = readCsv(out + "/signals.csv");
  ASSERT_EQ(c.rows.size(), 500u);
  for (const char* n : {"t", "tau_d_y.sole", "tau_y.sole", "zmp_x.sole", "foot_pitch.sole", "floor_pitch", "L_y", "rG_x",
                        "com_z", "base_z", "q.hip"})
    c.col(n);
  for (std::size_t i = 0; i < c.rows.size(); i += 37) {
    const double t = c.at(i, "t");
    EXPECT_NEAR(t, 0.001 * static_cast<double>(i), 1e-12);
    EXPECT_NEAR(c.at(i, "floor_pitch"), 15.0 * M_PI / 180.0 * std::sin(2 * M_PI * t), 1e-12) << "t = " << t;
  }
  // sticks.csv: every 0.375 s (the file's sticks_every), the bodies and the extra frames.
  std::ifstream sticks(out + "/sticks.csv");
  std::string header;
  std::getline(sticks, header);
  EXPECT_EQ(header, "t,kind,name,parent,x,y,z");
  std::map<std::string, int> times;
  for (std::string line; std::getline(sticks, line);) ++times[line.substr(0, line.find(','))];
  EXPECT_EQ(times.size(), 2u);  // 0 and 0.375 in the 0.5 s run
}

TEST(ScenarioRun, SameScenarioTwiceGivesTheSameStateHash) {
  const std::string a = scratchFile("twice_a"), b = scratchFile("twice_b");
  runScenario(kScenarios + "pendulum_moving_floor_1dof.yaml", a, {"--duration", "0.4"});
  runScenario(kScenarios + "pendulum_moving_floor_1dof.yaml", b, {"--duration", "0.4"});
  const nlohmann::json sa = readJson(a + "/summary.json"), sb = readJson(b + "/summary.json");
  EXPECT_EQ(sa["state_hash"], sb["state_hash"]);
  EXPECT_EQ(sa["run_hash"], sb["run_hash"]);
  EXPECT_EQ(fulcrum::test::readWhole(a + "/signals.csv"), fulcrum::test::readWhole(b + "/signals.csv"));
  // The library gives the same bits as the CLI.
  fulcrum::scenario::ScenarioSpec spec = fulcrum::scenario::loadScenario(kScenarios + "pendulum_moving_floor_1dof.yaml");
  fulcrum::scenario::setDuration(spec, 0.4);
  fulcrum::scenario::Runner r(spec);
  for (long k = 0; k < r.plannedSteps(); ++k) ASSERT_EQ(r.step(), fulcrum::sim::StepStatus::Ok);
  EXPECT_EQ(r.stepCount(), r.plannedSteps());
  EXPECT_EQ(fulcrum::io::hex64(r.world().stateHash()), sa["state_hash"].get<std::string>());
}

// --checkpoint-at K then --resume: the resumed run's summary.json is the
// uninterrupted run's in every field but the wall time (the metrics'
// accumulators and the run hash travel in the checkpoint), at a K between
// controller ticks, before a push and after a fall.
TEST(ScenarioRun, ResumedRunSummaryEqualsTheUninterruptedOne) {
  struct Case {
    std::string file, duration;
    long k;
  };
  const std::vector<Case> cases = {{kScenarios + "pendulum_moving_floor_2dof.yaml", "0.5", 901},
                                   {kData + "humanoid_stand.yaml", "0.3", 601},
                                   {kData + "pendulum_drop.yaml", "0.2", 700}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.file);
    const std::string full = scratchFile("resume_full"), first = scratchFile("resume_first"),
                      second = scratchFile("resume_second"), ck = scratchFile("resume.ckpt");
    runScenario(c.file, full, {"--duration", c.duration});
    runScenario(c.file, first, {"--duration", c.duration, "--checkpoint-at", std::to_string(c.k), "--checkpoint", ck});
    runScenario(c.file, second, {"--duration", c.duration, "--resume", ck});
    nlohmann::json a = readJson(full + "/summary.json"), b = readJson(second + "/summary.json");
    ASSERT_TRUE(a.contains("wall_time_s") && b.contains("wall_time_s"));
    a.erase("wall_time_s");
    b.erase("wall_time_s");
    ASSERT_EQ(a.size(), b.size());
    for (auto it = a.begin(); it != a.end(); ++it) EXPECT_EQ(it.value(), b[it.key()]) << "summary.json: " << it.key();
    EXPECT_EQ(b["first_step"], 1);
  }
}

TEST(ScenarioRun, ReplayOfTheLogIsIdentical) {
  const std::string out = scratchFile("replay");
  runScenario(kScenarios + "pendulum_moving_floor_2dof.yaml", out, {"--duration", "0.3"});
  const CliRun r = runCli({"replay", out + "/run.flog"});
  EXPECT_TRUE(r.exited && r.status == 0) << r.out << r.err;
  EXPECT_EQ(r.out.rfind("identical: 1200 steps", 0), 0u) << r.out;
  // A push with a link offset is recorded and replayed too.
  const std::string hover = scratchFile("replay_hover");
  runScenario(kData + "pendulum_hover.yaml", hover, {"--duration", "0.05"});
  const CliRun rh = runCli({"replay", hover + "/run.flog"});
  EXPECT_TRUE(rh.exited && rh.status == 0) << rh.out << rh.err;
  EXPECT_EQ(rh.out.rfind("identical: 200 steps", 0), 0u) << rh.out;
}

// ---- metrics with known answers -----------------------------------------------

// Upright and symmetric under the balance controller: nothing moves.
TEST(ScenarioMetrics, StandingStillHasNoLiftNoZmpOffsetNoTorqueError) {
  const std::string out = scratchFile("stand");
  runScenario(kData + "pendulum_stand.yaml", out);
  const nlohmann::json s = readJson(out + "/summary.json");
  EXPECT_FALSE(s["fell"].get<bool>());
  EXPECT_EQ(s["foot_lift_time_s"].get<double>(), 0.0);
  EXPECT_LT(s["zmp_max_offset_m"].get<double>(), 1e-9);
  EXPECT_LT(s["torque_rms_error"].get<double>(), 1e-9);
  // Settled: the base (the foot, its frame on the sole) sunk by the static
  // deflection M g / (4 k) = 2.8 * 9.81 / 8e4 of the four springs.
  EXPECT_NEAR(s["metrics"]["min_base_height_m"].get<double>(), -2.8 * 9.81 / 8.0e4, 1e-7);
  // Gains from poles a = 4, b = 8 (eq. 12 linearised, docs/control.md) with M = 2.8 kg and
  // the CoG 0.24214285714 m above the sole centre (the URDF's numbers; settling sinks both alike).
  const double M = 2.8, g = 9.81, h = 0.24214285714285714;
  EXPECT_NEAR(s["gains"]["k_py"].get<double>(), 12.0, 1e-12);
  EXPECT_NEAR(s["gains"]["k_vx"].get<double>(), M * g + M * h * 32.0, 1e-9);
  EXPECT_NEAR(s["gains"]["k_vy"].get<double>(), -(M * g + M * h * 32.0), 1e-9);
}

// Leaning forward on a position-held hip: at rest the ZMP is under the CoG.
TEST(ScenarioMetrics, LeaningAtRestPutsTheZmpUnderTheCentreOfGravity) {
  const std::string out = scratchFile("lean");
  runScenario(kData + "pendulum_lean.yaml", out);
  const nlohmann::json s = readJson(out + "/summary.json");
  EXPECT_FALSE(s["fell"].get<bool>());
  EXPECT_EQ(s["foot_lift_time_s"].get<double>(), 0.0);
  EXPECT_TRUE(s["torque_rms_error"].is_null());  // no balance controller
  const Csv c = readCsv(out + "/signals.csv");
  const std::size_t last = c.rows.size() - 1;
  // Upper link 2 kg, CoM 0.2 m above the hip, hip at 0.05 rad: x_G = 2 * 0.2 sin(0.05) / 2.8,
  // plus the foot's own tilt under the load (k_e = 200 N m/rad): about 0.24 m x 1 mrad.
  const double xg = 2.0 * 0.2 * std::sin(0.05) / 2.8;
  EXPECT_NEAR(c.at(last, "zmp_x.sole"), xg, 5e-4);
  EXPECT_NEAR(c.at(last, "zmp_x.sole"), c.at(last, "com_x"), 1e-6);  // statics: CoP under the CoG
  // The foot tilts by tau / k_e with tau = M g x_G.
  EXPECT_NEAR(c.at(last, "foot_pitch.sole"), 2.8 * 9.81 * c.at(last, "com_x") / 200.0, 5e-5);
  EXPECT_GE(s["zmp_max_offset_m"].get<double>(), c.at(last, "zmp_x.sole") - 1e-12);
}

// Released in the air: the sole never touches, the CoG falls freely.
TEST(ScenarioMetrics, FreeFallIsLiftedThroughoutAndFallsAirborne) {
  const std::string out = scratchFile("drop");
  runScenario(kData + "pendulum_drop.yaml", out);
  const nlohmann::json s = readJson(out + "/summary.json");
  EXPECT_NEAR(s["foot_lift_time_s"].get<double>(), 0.2, 1e-12);  // all 800 steps
  EXPECT_EQ(s["zmp_max_offset_m"].get<double>(), 0.0);            // never loaded
  EXPECT_TRUE(s["fell"].get<bool>());
  EXPECT_EQ(s["fell_reason"], "airborne");  // metrics.fell.max_airborne_s = 0.1
  EXPECT_NEAR(s["fell_time_s"].get<double>(), 0.10025, 1e-12);  // first step with more than 0.1 s in the air
  // Semi-implicit Euler free fall: after n steps z = z0 - g dt^2 n (n + 1) / 2.
  const Csv c = readCsv(out + "/signals.csv");
  const double dt = 0.00025, g = 9.81;
  for (std::size_t i : {std::size_t(0), std::size_t(50), std::size_t(100), std::size_t(199)}) {
    const double n = 4.0 * static_cast<double>(i);
    EXPECT_NEAR(c.at(i, "com_z") - c.at(0, "com_z"), -g * dt * dt * n * (n + 1) / 2, 1e-12) << "row " << i;
  }
}

// A push with an offset in the link frame: the recorded wrench and the CoG.
TEST(ScenarioMetrics, PushAtALinkOffsetActsAtThatPoint) {
  const std::string out = scratchFile("hover");
  runScenario(kData + "pendulum_hover.yaml", out);
  const fulcrum::io::LogReader log(out + "/run.flog");
  // First step: the upper link's CoM is at (0, 0, 0.5 + 0.12 + 0.2) in the world,
  // 0.2 above the link's origin; the recorded wrench is about the link origin
  // (world axes), so a force (1, 0, 27.468) there has the moment (0, 0.2, 0).
  const int ty = log.layout().index("ext.upper.ty"), fx = log.layout().index("ext.upper.fx"),
            fz = log.layout().index("ext.upper.fz"), tx = log.layout().index("ext.upper.tx");
  ASSERT_GE(ty, 0);
  EXPECT_NEAR(log.f64(0, ty), 0.2, 1e-12);
  EXPECT_NEAR(log.f64(0, tx), 0.0, 1e-12);
  EXPECT_EQ(log.f64(0, fx), 1.0);
  EXPECT_EQ(log.f64(0, fz), 27.468);
  // M g up: the CoG keeps its height; 1 N forward: x_G = (1 / 2.8) t^2 / 2 (semi-implicit Euler steps).
  const Csv c = readCsv(out + "/signals.csv");
  const std::size_t last = c.rows.size() - 1;
  // (to the integrator's error: the push also turns the robot)
  EXPECT_NEAR(c.at(last, "com_z"), c.at(0, "com_z"), 1e-6);
  const double n = 4.0 * static_cast<double>(last), dt = 0.00025;
  EXPECT_NEAR(c.at(last, "com_x"), (1.0 / 2.8) * dt * dt * n * (n + 1) / 2, 1e-9);
}

// ---- the humanoid, and no heap allocation while stepping --------------------------

TEST(ScenarioRun, HumanoidStandsWithArmsMotionAndPush) {
  const std::string out = scratchFile("humanoid");
  const CliRun r = runCli({"run", kData + "humanoid_stand.yaml", "--out", out, "--duration", "0.5"});
  ASSERT_TRUE(r.exited && r.status == 0) << r.err;
  EXPECT_EQ(r.err, "");  // stderr is not a terminal: no progress bar
  EXPECT_NE(r.out.find("scenario humanoid_stand: did not fall"), std::string::npos) << r.out;
  const nlohmann::json s = readJson(out + "/summary.json");
  EXPECT_EQ(s["metrics_kind"], "humanoid");
  EXPECT_FALSE(s["fell"].get<bool>());
  EXPECT_TRUE(s["com_inside_support"].get<bool>());
  for (const char* k : {"com_max_offset_m", "min_base_height_m", "angular_momentum_rms"}) EXPECT_TRUE(s[k].is_number()) << k;
  // The support polygon of two 0.10 x 0.06 m soles at y = +-0.045: the CoG stays near its centre.
  EXPECT_LT(s["com_max_offset_m"].get<double>(), 0.02);
  // The pelvis starts at its standing height (docs/robots.md) minus the settle deflection.
  EXPECT_GT(s["min_base_height_m"].get<double>(), 0.25);
  const Csv c = readCsv(out + "/signals.csv");
  // The arms follow the keyframe: -20 deg at t = 0.6 s, minimum jerk from 0 (beyond 0.5 s: check the half-way point).
  const std::size_t row = 300;  // t = 0.3 s, tau = 0.5: x = x1 (10/8 - 15/16 + 6/32) = x1 / 2
  EXPECT_NEAR(c.at(row, "t"), 0.3, 1e-12);
  EXPECT_NEAR(c.at(row, "q.l_shoulder_pitch"), -10.0 * M_PI / 180.0, 0.01);
}

TEST(ScenarioRun, SteppingDoesNotAllocate) {
  const fulcrum::scenario::ScenarioSpec spec = fulcrum::scenario::loadScenario(kData + "humanoid_stand.yaml");
  fulcrum::scenario::Runner r(spec);
  for (int k = 0; k < 8; ++k) ASSERT_EQ(r.step(), fulcrum::sim::StepStatus::Ok);  // warm-up
  fulcrum::test::alloc::count = 0;
  fulcrum::test::alloc::counting = true;
  int bad = 0;
  for (int k = 0; k < 1200; ++k) bad += r.step() != fulcrum::sim::StepStatus::Ok;  // through the push (0.2 s) and the motion
  fulcrum::test::alloc::counting = false;
  EXPECT_EQ(bad, 0);
  EXPECT_EQ(fulcrum::test::alloc::count.load(), 0);
  EXPECT_NE(r.lastExternal().size(), 0u);
  // The counter sees allocations in this binary.
  fulcrum::test::alloc::counting = true;
  std::vector<double>* probe = new std::vector<double>(3);
  fulcrum::test::alloc::counting = false;
  delete probe;
  EXPECT_GT(fulcrum::test::alloc::count.load(), 0);
}

// Logging hangs off the step loop without allocating: every step's window
// (the other observers' beforeStep, the step, the log writer's onStep) is
// counted by a pair of observers placed first and last.
TEST(ScenarioRun, SteppingWithTheLogDoesNotAllocate) {
  struct Start : fulcrum::scenario::RunObserver {
    void beforeStep(const fulcrum::scenario::Runner& r) override {
      if (r.stepCount() >= 8) fulcrum::test::alloc::counting = true;  // after a warm-up
    }
  } start;
  struct Stop : fulcrum::scenario::RunObserver {
    long counted = 0;
    void onStep(const fulcrum::scenario::Runner& r) override {
      if (fulcrum::test::alloc::counting.load()) ++counted;
      fulcrum::test::alloc::counting = false;
      (void)r;
    }
  } stop;
  fulcrum::scenario::ScenarioSpec spec = fulcrum::scenario::loadScenario(kData + "humanoid_stand.yaml");
  fulcrum::scenario::setDuration(spec, 0.3);  // through the push at 0.2 s
  fulcrum::scenario::Runner r(spec);
  const std::string log = (std::filesystem::temp_directory_path() / "fulcrum_noalloc_log.flog").string();
  fulcrum::scenario::LogObserver logger(log);
  fulcrum::test::alloc::count = 0;
  ASSERT_EQ(r.run({&start, &logger, &stop}), fulcrum::sim::StepStatus::Ok);
  fulcrum::test::alloc::counting = false;
  EXPECT_EQ(stop.counted, r.plannedSteps() - 8);
  EXPECT_EQ(fulcrum::test::alloc::count.load(), 0) << "heap allocations while stepping and logging";
  EXPECT_EQ(logger.records(), r.plannedSteps());
  std::filesystem::remove(log);
}

// The whole chain (estimator, eq. 12, contact-torque loops, servo, contact) on a
// slow moving floor: the paper's qualitative result (Figs. 10-11).
TEST(ScenarioRun, SlowMovingFloorTwoDofRealisesTheTorqueOneDofLifts) {
  const std::string a = scratchFile("slow1"), b = scratchFile("slow2");
  runScenario(kData + "pendulum_floor_slow_1dof.yaml", a);
  runScenario(kData + "pendulum_floor_slow_2dof.yaml", b);
  const nlohmann::json s1 = readJson(a + "/summary.json"), s2 = readJson(b + "/summary.json");
  EXPECT_FALSE(s1["fell"].get<bool>());
  EXPECT_FALSE(s2["fell"].get<bool>());
  EXPECT_LT(s2["torque_rms_error"].get<double>(), 0.3 * s1["torque_rms_error"].get<double>());
  EXPECT_EQ(s2["foot_lift_time_s"].get<double>(), 0.0);
  EXPECT_GT(s1["foot_lift_time_s"].get<double>(), 0.0);
  EXPECT_LT(s2["zmp_max_offset_m"].get<double>(), s1["zmp_max_offset_m"].get<double>());
}

// ---- The flat state is the whole state: branching, pushes, divergence ----------

namespace branch {
using fulcrum::scenario::Runner;
std::vector<double> flat(const fulcrum::sim::World& w) {
  std::vector<double> x(w.stateSize());
  w.getState(x.data());
  return x;
}
Runner pushRunner() { return Runner(fulcrum::scenario::loadScenario(kScenarios + "humanoid_push_one_leg.yaml")); }
constexpr long kIntoPush = 4002;  // the push starts at t = 1 s = step 4000
void stepTo(Runner& r, long step) {
  while (r.world().state().step < step) ASSERT_EQ(r.step(), fulcrum::sim::StepStatus::Ok);
}
// The hash after set_state(x) and 200 steps: the reference every branch must give.
std::uint64_t reference(const std::vector<double>& x) {
  Runner r = pushRunner();
  stepTo(r, kIntoPush);
  EXPECT_TRUE(r.world().setState(x.data(), x.size()));
  for (int k = 0; k < 200; ++k) EXPECT_EQ(r.step(), fulcrum::sim::StepStatus::Ok);
  return r.world().stateHash();
}
}  // namespace branch

// After setState / restore / reset the future depends only on the state and the
// inputs from then on: a push pending from a step1() (the scenario's push,
// applied by step1) is dropped, not applied a second time.
TEST(ScenarioBranch, SetStateRestoreAndResetDropThePendingPush) {
  using namespace branch;
  Runner a = pushRunner();
  stepTo(a, kIntoPush);
  const std::vector<double> x = flat(a.world());
  const fulcrum::sim::SimState ck = a.world().save();
  const std::uint64_t ref = reference(x);

  // Mid-split: step1 applied the push, then the state is set back.
  a.step1();
  ASSERT_TRUE(a.world().setState(x.data(), x.size()));
  EXPECT_FALSE(a.world().step1Pending());
  for (int k = 0; k < 200; ++k) ASSERT_EQ(a.step(), fulcrum::sim::StepStatus::Ok);
  EXPECT_EQ(a.world().stateHash(), ref) << "setState after step1";

  // The same through restore().
  Runner b = pushRunner();
  stepTo(b, kIntoPush);
  b.step1();
  b.world().restore(ck);
  for (int k = 0; k < 200; ++k) ASSERT_EQ(b.step(), fulcrum::sim::StepStatus::Ok);
  EXPECT_EQ(b.world().stateHash(), ref) << "restore after step1";

  // An embedder's wrench pending when the state is set is dropped as well.
  Runner c = pushRunner();
  stepTo(c, kIntoPush);
  c.world().applyExternalWrench(1, fulcrum::Force(fulcrum::Vec3::Zero(), fulcrum::Vec3(0, 40, 0)));
  ASSERT_TRUE(c.world().setState(x.data(), x.size()));
  for (int k = 0; k < 200; ++k) ASSERT_EQ(c.step(), fulcrum::sim::StepStatus::Ok);
  EXPECT_EQ(c.world().stateHash(), ref) << "setState after applyExternalWrench";

  // reset() in the middle of a split step: the run from the start is a fresh one's.
  Runner d = pushRunner(), fresh = pushRunner();
  stepTo(d, kIntoPush);
  d.step1();
  d.reset();
  stepTo(d, kIntoPush + 200);
  stepTo(fresh, kIntoPush + 200);
  EXPECT_EQ(d.world().stateHash(), fresh.world().stateHash()) << "reset after step1";
}

// A diverged step changes nothing of the state (flat state and hash, with the
// balance controller, held sensors and contact anchors), and setState after it
// gives the same future as a fresh branch.
TEST(ScenarioBranch, ADivergedStepIsSideEffectFree) {
  using namespace branch;
  Runner a = pushRunner();
  stepTo(a, kIntoPush + 2);  // a step that starts with a controller update
  ASSERT_TRUE(a.world().controlDue());
  const std::vector<double> x = flat(a.world());
  const std::uint64_t h = a.world().stateHash();
  a.world().applyExternalWrench(1, fulcrum::Force(fulcrum::Vec3::Zero(), fulcrum::Vec3(1e9, 0, 0)));
  ASSERT_EQ(a.step(), fulcrum::sim::StepStatus::Diverged);
  EXPECT_EQ(a.world().stateHash(), h);
  EXPECT_EQ(flat(a.world()), x);  // every entry bit for bit: anchors, statuses, sensors, noise, controller, commands
  // Split: step1, commands written, step2 diverges: all undone too.
  a.step1();
  a.world().commands().value[0] += 0.5;
  ASSERT_EQ(a.step2(), fulcrum::sim::StepStatus::Diverged);  // the 1e9 N wrench is still pending
  EXPECT_EQ(a.world().stateHash(), h);
  EXPECT_EQ(flat(a.world()), x);
  // Then branch from x: the dropped wrench does not come back.
  Runner b = pushRunner();
  stepTo(b, kIntoPush + 2);
  ASSERT_TRUE(b.world().setState(x.data(), x.size()));
  for (int k = 0; k < 200; ++k) ASSERT_EQ(b.step(), fulcrum::sim::StepStatus::Ok);
  ASSERT_TRUE(a.world().setState(x.data(), x.size()));
  for (int k = 0; k < 200; ++k) ASSERT_EQ(a.step(), fulcrum::sim::StepStatus::Ok);
  EXPECT_EQ(a.world().stateHash(), b.world().stateHash());
}

// physics.gravity: the model's gravity, validated, recorded in the log header.
TEST(ScenarioGravity, KeySetsTheModelGravityAndIsValidated) {
  namespace sc = fulcrum::scenario;
  const std::string base = "robot: {urdf: " + std::string(FULCRUM_SOURCE_DIR) +
                           "/tests/data/cli/pendulum.urdf, floating: false}\nphysics: {duration: 0.01";
  {
    sc::Runner r(sc::parseScenarioText(base + "}\n", "g.yaml", "."));
    EXPECT_EQ(r.world().model().gravity, fulcrum::Vec3(0, 0, -9.81));
  }
  sc::Runner r(sc::parseScenarioText(base + ", gravity: [0.5, 0, -1.62]}\n", "g.yaml", "."));
  EXPECT_EQ(r.world().model().gravity, fulcrum::Vec3(0.5, 0, -1.62));
  const nlohmann::json h = nlohmann::json::parse(r.logHeader());
  EXPECT_EQ(h["gravity"], nlohmann::json::parse("[0.5, 0.0, -1.62]"));
  // The replay runner takes the recorded gravity.
  EXPECT_EQ(sc::makeReplayRunner(r.logHeader(), "g.flog")->world().model().gravity, fulcrum::Vec3(0.5, 0, -1.62));
  auto error = [&](const std::string& g) {
    try {
      sc::parseScenarioText(base + ", gravity: " + g + "}\n", "g.yaml", ".");
    } catch (const sc::ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error("[0, -9.81]").find("g.yaml: physics.gravity: expected a list of 3 numbers"), std::string::npos) << error("[0, -9.81]");
  EXPECT_NE(error("[0, 0, .nan]").find("physics.gravity[2]: expected a finite number"), std::string::npos) << error("[0, 0, .nan]");
  EXPECT_NE(error("[0, 0, -2000]").find("physics.gravity: expected |g| <= 1000 m/s^2, got |g| = 2000"), std::string::npos)
      << error("[0, 0, -2000]");
}

// A pendulum released from the same angle swings with period ~ sqrt(l / g):
// the World uses the scenario's gravity (a quarter of it: twice the period).
TEST(ScenarioGravity, TheWorldFallsWithTheScenarioGravity) {
  namespace sc = fulcrum::scenario;
  auto fall = [](const std::string& g) {
    sc::Runner r(sc::parseScenarioText("robot: {urdf: " + std::string(FULCRUM_SOURCE_DIR) +
                                           "/tests/data/cli/pendulum.urdf, floating: false}\nphysics: {duration: 0.1" + g + "}\n",
                                       "g.yaml", "."));
    fulcrum::VecX q = r.world().model().neutral(), v = fulcrum::VecX::Zero(r.world().model().nv);
    q[0] = 0.1;
    r.world().reset(q, v);
    for (int k = 0; k < 400; ++k) EXPECT_EQ(r.world().step(), fulcrum::sim::StepStatus::Ok);
    return r.world().state().v[0];
  };
  const double v1 = fall(""), v4 = fall(", gravity: [0, 0, -2.4525]");
  ASSERT_NE(v1, 0.0);
  // Small swing at time t << period: v ~ -(g/l) theta0 t, so a quarter of g gives
  // about a quarter of the rate (to the nonlinearity's few per cent).
  EXPECT_NEAR(v4 / v1, 0.25, 0.03);
}

// initial.settle on a tilted static ground: the sole starts at the ground's
// static depth M (-g . n) / (N k), so the normal springs barely move at the start.
TEST(ScenarioSettle, SettleOnATiltedGroundStartsAtTheStaticDepth) {
  namespace sc = fulcrum::scenario;
  // free_body.urdf: 2 kg, CoM at (0.1, -0.05, 0.2); a 0.6 x 0.3 m 3 x 3 sole centred
  // under it (wide enough that the tilt the slope's moment causes lifts no point),
  // on a static ground tilted 20 deg about y, the body tilted with it (mu 0.8 holds it).
  const std::string text = "robot: {urdf: " + std::string(FULCRUM_SOURCE_DIR) + "/tests/data/cli/free_body.urdf}\n"
                           "physics: {duration: 0.2}\n"
                           "ground: {kind: static, pose: {rpy_deg: [0, 20, 0]}}\n"
                           "contact: {soles: [{name: s, frame: body, placement: {position: [0.1, -0.05, 0]}, length: 0.6, "
                           "width: 0.3, grid: [3, 3]}]}\n"
                           "initial: {base: {rpy_deg: [0, 20, 0]}, settle: true}\n";
  sc::Runner r(sc::parseScenarioText(text, "tilted.yaml", "."));
  const fulcrum::Vec3 n = fulcrum::sim::rpyToMatrix(fulcrum::Vec3(0, 20, 0) * M_PI / 180.0).col(2);
  const fulcrum::Vec3 c_body(0.1, -0.05, 0.0);  // the sole centre: its height along n is the mean depth
  auto com = [&]() {
    const fulcrum::VecX& q = r.world().state().q;
    return fulcrum::Vec3(q.head<3>() + fulcrum::Quat(q[3], q[4], q[5], q[6]).toRotationMatrix() * c_body);
  };
  const double z0 = com().dot(n);
  const double depth = 2.0 * 9.81 * std::cos(20 * M_PI / 180.0) / (9 * 2.0e4);
  double worst = 0.0;
  for (int k = 0; k < 800; ++k) {  // 0.2 s
    ASSERT_EQ(r.step(), fulcrum::sim::StepStatus::Ok);
    worst = std::max(worst, std::abs(com().dot(n) - z0));
  }
  std::printf("settle on a 20 deg ground: static depth %.4g m, initial depth %.4g m, largest motion of the sole "
              "centre along the normal in 0.2 s: %.3g m\n",
              depth, -z0, worst);
  EXPECT_NEAR(-z0, depth, 1e-9 * depth);
  // Measured 1.1e-10 m. The old settle (M g / (N k), no cos) started 6.6 um
  // (6.4 % of the depth) too deep, and the sole bounced by about that much.
  EXPECT_LT(worst, 1e-3 * depth);
}
