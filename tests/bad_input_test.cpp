// Bad files and bad input: `fulcrum` must print exactly one stderr line that
// names the file and the culprit, and exit 1 (bad input) or 2 (bad command
// line), never crash or hang. The URDF cases are also checked at the loader
// level (fulcrum::robots::loadUrdfFile throws ModelError). Fixtures: tests/data/bad/.
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli_run.h"
#include "fulcrum/robots/urdf_loader.h"
#include "test_util.h"

namespace fulcrum::test {
namespace {

const std::string kPendulum = testData("cli/pendulum.urdf");
const std::string kGoodStates = testData("cli/good_states.json");

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

bool containsNoCase(const std::string& hay, const std::string& needle) {
  return lower(hay).find(lower(needle)) != std::string::npos;
}

// The run failed cleanly: exit `status`, nothing on stdout, one stderr line
// naming `file` (when given) and every culprit.
void expectOneLineError(const CliRun& r, int status, const std::string& file, const std::vector<std::string>& culprits) {
  ASSERT_TRUE(r.exited) << "killed by signal " << r.signal << "; stderr: " << r.err;
  EXPECT_EQ(r.status, status) << r.err;
  EXPECT_EQ(r.out, "");
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "not one line:\n" << r.err;
  EXPECT_EQ(r.err.back(), '\n');
  EXPECT_EQ(r.err.rfind("fulcrum: error: ", 0), 0u) << r.err;
  if (!file.empty()) {
    EXPECT_NE(r.err.find(file), std::string::npos) << "file not named: " << r.err;
  }
  for (const std::string& c : culprits) EXPECT_TRUE(containsNoCase(r.err, c)) << "'" << c << "' not in: " << r.err;
}

// ---------------------------------------------------------------------------
// URDF files

struct UrdfCase {
  std::string file;  // in tests/data/bad
  std::vector<std::string> culprits;
};

std::ostream& operator<<(std::ostream& o, const UrdfCase& c) { return o << c.file; }

const std::vector<UrdfCase> kUrdfCases = {
    {"empty.urdf", {"empty"}},
    {"truncated.urdf", {"invalid URDF", "error reading"}},
    {"not_xml.urdf", {"not an XML document"}},
    {"binary.urdf", {"not an XML document"}},
    {"not_urdf.urdf", {"'robot' element"}},
    {"unknown_joint_type.urdf", {"elbow", "hinge"}},
    {"planar_joint.urdf", {"shoulder", "planar"}},
    {"missing_parent_link.urdf", {"wrist", "parent link [forearm]"}},
    {"missing_child_link.urdf", {"wrist", "child link [gripper]"}},
    {"missing_limits.urdf", {"shoulder", "limits"}},
    {"cycle.urdf", {"link 'upper'", "'hip'", "'loop'", "loop"}},
    {"cycle_no_root.urdf", {"no root link"}},
    // A loop apart from the tree: urdfdom parsed it (and leaked it; LeakSanitizer in scripts/sanitize.sh).
    {"loop_detached.urdf", {"link 'ring_a'", "'a_to_b'", "'b_to_a'", "form a loop"}},
    // Found by fuzz_urdf: a joint name with a newline (&#10; or a raw one) made a two-line error.
    {"fuzz/urdf_name_newline.urdf", {"joint 'sli\\n", "zero-length axis"}},
    // Found by fuzz_urdf: "%n" in a vector component reached urdfdom's log as a printf format (SEGV).
    {"fuzz/urdf_percent_format.urdf", {"<origin> attribute 'xyz'", "contains '%'"}},
    {"several_roots.urdf", {"two root links", "base", "stray"}},
    {"duplicate_link.urdf", {"link 'arm'", "not unique"}},
    {"duplicate_joint.urdf", {"joint 'shoulder'", "not unique"}},
    {"negative_mass.urdf", {"link 'arm'", "negative mass -2"}},
    {"nan_mass.urdf", {"[arm]", "mass [nan]"}},
    {"inf_mass.urdf", {"[arm]", "mass [inf]"}},
    {"mass_absurd.urdf", {"link 'arm'", "absurd mass"}},
    {"inertia_nan.urdf", {"[arm]", "iyy"}},
    {"inertia_not_pd.urdf", {"link 'arm'", "not positive semi-definite", "-0.01"}},
    {"inertial_origin_nan.urdf", {"[arm]", "[nan]"}},
    {"zero_axis.urdf", {"joint 'shoulder'", "zero-length axis"}},
    {"axis_nan.urdf", {"joint [shoulder]", "axis", "[nan]"}},
    {"limits_inverted.urdf", {"joint 'shoulder'", "lower limit 1 exceeds upper limit -1"}},
    {"origin_nan.urdf", {"joint [shoulder]", "origin", "[nan]"}},
    {"origin_rpy_nan.urdf", {"joint [shoulder]", "origin", "[nan]"}},
    {"origin_inf.urdf", {"joint [shoulder]", "origin", "[inf]"}},
    {"origin_absurd.urdf", {"joint 'shoulder'", "absurd origin offset 1000000000 m"}},
    {"origin_huge.urdf", {"joint 'shoulder'", "absurd origin offset 1.0000000000000001e+300 m"}},
};

class BadUrdf : public ::testing::TestWithParam<UrdfCase> {};

TEST_P(BadUrdf, InfoPrintsOneLineNamingFileAndCulprit) {
  const std::string path = testData("bad/" + GetParam().file);
  ASSERT_TRUE(std::filesystem::exists(path)) << path;
  expectOneLineError(runCli({"info", path}), 1, path, GetParam().culprits);
  expectOneLineError(runCli({"info", path, "--floating", "--json"}), 1, path, GetParam().culprits);
}

TEST_P(BadUrdf, DynamicsPrintsTheSameLine) {
  const std::string path = testData("bad/" + GetParam().file);
  const CliRun info = runCli({"info", path});
  const CliRun dyn = runCli({"dynamics", path, "--input", kGoodStates});
  expectOneLineError(dyn, 1, path, GetParam().culprits);
  EXPECT_EQ(dyn.err, info.err);
}

TEST_P(BadUrdf, LoaderThrowsModelErrorNamingFileAndCulprit) {
  const std::string path = testData("bad/" + GetParam().file);
  for (const bool floating : {false, true}) {
    try {
      robots::loadUrdfFile(path, robots::UrdfOptions{floating});
      ADD_FAILURE() << path << " loaded";
    } catch (const ModelError& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind(path + ": ", 0), 0u) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
      for (const std::string& c : GetParam().culprits) EXPECT_TRUE(containsNoCase(what, c)) << c << " not in: " << what;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Fixtures, BadUrdf, ::testing::ValuesIn(kUrdfCases),
                         [](const ::testing::TestParamInfo<UrdfCase>& info) {
                           std::string n = info.param.file.substr(0, info.param.file.find('.'));
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

TEST(BadUrdfFile, NonexistentFile) {
  const std::string path = testData("bad/no_such_robot.urdf");
  ASSERT_FALSE(std::filesystem::exists(path));
  expectOneLineError(runCli({"info", path}), 1, path, {"no such file"});
  try {
    robots::loadUrdfFile(path);
    ADD_FAILURE() << "loaded";
  } catch (const ModelError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": cannot open file: no such file");
  }
}

TEST(BadUrdfFile, DirectoryInsteadOfFile) {
  const std::string dir = scratchFile("robot_dir.urdf");
  std::filesystem::create_directories(dir);
  expectOneLineError(runCli({"info", dir}), 1, dir, {"directory"});
  EXPECT_THROW(robots::loadUrdfFile(dir), ModelError);
}

TEST(BadUrdfFile, FifoIsRefusedWithoutBlocking) {
  const std::string fifo = scratchFile("robot.fifo");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  expectOneLineError(runCli({"info", fifo}, 20), 1, fifo, {"not a regular file"});
  try {
    robots::loadUrdfFile(fifo);
    ADD_FAILURE() << "loaded";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos) << e.what();
  }
  std::filesystem::remove(fifo);
}

TEST(BadUrdfFile, UnreadableFile) {
  const std::string path = writeScratch("locked.urdf", readWhole(kPendulum));
  ASSERT_EQ(::chmod(path.c_str(), 0), 0);
  if (::access(path.c_str(), R_OK) == 0) {
    std::filesystem::remove(path);
    GTEST_SKIP() << "running with permission to read a mode-000 file (root)";
  }
  expectOneLineError(runCli({"info", path}), 1, path, {"permission denied"});
  try {
    robots::loadUrdfFile(path);
    ADD_FAILURE() << "loaded";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("ermission denied"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

// ---------------------------------------------------------------------------
// dynamics input files (model: tests/data/cli/pendulum.urdf, joint "hinge")

struct InputCase {
  std::string file;  // in tests/data/bad
  bool floating;
  std::vector<std::string> culprits;
};

std::ostream& operator<<(std::ostream& o, const InputCase& c) { return o << c.file; }

const std::vector<InputCase> kInputCases = {
    {"empty.json", false, {"empty"}},
    {"malformed.json", false, {"invalid JSON", "line 3, column 1", "unexpected end of input"}},
    {"state_nan_literal.json", false, {"invalid JSON", "line 1, column 30", "invalid literal"}},
    {"not_object.json", false, {"expected a JSON object", "array"}},
    {"unknown_top_key.json", false, {"unknown key 'sample'"}},
    {"samples_missing.json", false, {"missing 'samples'"}},
    {"samples_not_array.json", false, {"samples:", "expected an array", "object"}},
    {"sample_not_object.json", false, {"samples[1]:", "expected an object", "42"}},
    {"sample_unknown_key.json", false, {"samples[0]:", "unknown key 'qdd'"}},
    {"gravity_length.json", false, {"gravity:", "expected 3 numbers, got 2"}},
    {"gravity_string.json", false, {"gravity:", "string", "earth"}},
    {"state_null.json", false, {"samples[0].q.hinge:", "null"}},
    {"state_inf.json", false, {"samples[1].v.hinge:", "-1e999", "not finite"}},
    {"state_absurd.json", false, {"samples[2].tau.hinge:", "absurd value 3e+07"}},
    {"state_string.json", false, {"samples[0].q.hinge:", "expected a number", "string"}},
    {"state_boolean.json", false, {"samples[0].v.hinge:", "expected a number", "boolean"}},
    {"missing_q.json", false, {"samples[0]:", "missing 'q'"}},
    {"q_not_object.json", false, {"samples[0].q:", "expected an object", "array"}},
    {"missing_q_joint.json", false, {"samples[0].q:", "missing joint 'hinge'"}},
    {"missing_v_joint.json", false, {"samples[0].v:", "missing joint 'hinge'"}},
    {"missing_tau_joint.json", false, {"samples[1].tau:", "missing joint 'hinge'"}},
    {"unknown_joint.json", false, {"samples[0].q:", "unknown joint 'elbow'"}},
    {"base_without_floating.json", false, {"samples[0].base:", "fixed base", "--floating"}},
    {"base_missing.json", true, {"samples[0]:", "missing 'base'", "--floating"}},
    {"base_missing_field.json", true, {"samples[0].base:", "missing 'angular_velocity'"}},
    {"base_position_string.json", true, {"samples[0].base.position:", "expected an array of 3 numbers", "string"}},
    {"base_velocity_null.json", true, {"samples[0].base.linear_velocity[1]:", "null"}},
    {"base_absurd_position.json", true, {"samples[0].base.position[2]:", "absurd value 2e+06"}},
    {"quaternion_norm.json", true, {"samples[0].base.quaternion_wxyz:", "norm 1.00004999875", "not 1"}},
    {"quaternion_zero.json", true, {"samples[0].base.quaternion_wxyz:", "norm 0 "}},
    {"quaternion_length.json", true, {"samples[0].base.quaternion_wxyz:", "expected 4 numbers, got 3"}},
};

class BadInput : public ::testing::TestWithParam<InputCase> {};

TEST_P(BadInput, DynamicsPrintsOneLineNamingFileAndCulprit) {
  const InputCase& c = GetParam();
  const std::string path = testData("bad/" + c.file);
  ASSERT_TRUE(std::filesystem::exists(path)) << path;
  std::vector<std::string> args{"dynamics", kPendulum, "--input", path};
  if (c.floating) args.push_back("--floating");
  expectOneLineError(runCli(args), 1, path, c.culprits);
  // Nothing is written to --output when the input is bad.
  const std::string out = scratchFile("never.json");
  args.insert(args.end(), {"--output", out});
  expectOneLineError(runCli(args), 1, path, c.culprits);
  EXPECT_FALSE(std::filesystem::exists(out));
}

INSTANTIATE_TEST_SUITE_P(Fixtures, BadInput, ::testing::ValuesIn(kInputCases),
                         [](const ::testing::TestParamInfo<InputCase>& info) {
                           std::string n = info.param.file.substr(0, info.param.file.find('.'));
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

TEST(BadInputFile, TheGoodStatesFileIsGood) {
  // The counterpart of every case above: the same model and a valid input pass.
  const CliRun r = runCli({"dynamics", kPendulum, "--input", kGoodStates});
  ASSERT_TRUE(r.exited);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_NE(r.out.find("\"hinge\""), std::string::npos);
}

TEST(BadInputFile, NonexistentInput) {
  const std::string path = testData("bad/no_such_states.json");
  expectOneLineError(runCli({"dynamics", kPendulum, "--input", path}), 1, path, {"cannot open input file", "no such file"});
}

TEST(BadInputFile, UnwritableOutput) {
  const std::string out = scratchFile("missing_dir") + "/out.json";
  expectOneLineError(runCli({"dynamics", kPendulum, "--input", kGoodStates, "--output", out}), 1, out,
                     {"cannot write output file", "no such file"});
}

// ---------------------------------------------------------------------------
// command line (exit 2)

struct UsageCase {
  std::vector<std::string> args;
  std::vector<std::string> culprits;
};

TEST(BadUsage, CommandLineErrorsExitTwoWithOneLine) {
  const std::vector<UsageCase> cases = {
      {{}, {"subcommand is required"}},
      {{"dynamic", kPendulum}, {"dynamic"}},
      {{"dynamics", kPendulum}, {"--input", "required"}},
      {{"dynamics", "--input", kGoodStates}, {"model", "required"}},
      {{"dynamics", kPendulum, "--input"}, {"--input"}},
      {{"info"}, {"model", "required"}},
      {{"info", kPendulum, "--flaoting"}, {"--flaoting"}},
      {{"info", kPendulum, "extra.urdf"}, {"extra.urdf"}},
      {{"dynamics", kPendulum, "--input", kGoodStates, "--input", kGoodStates}, {"--input"}},
      {{"demo", "now"}, {"now"}},
  };
  for (const UsageCase& c : cases) {
    std::string line;
    for (const std::string& a : c.args) line += " " + a;
    SCOPED_TRACE("fulcrum" + line);
    expectOneLineError(runCli(c.args), 2, "", c.culprits);
  }
}

// ---------------------------------------------------------------------------
// Scenarios, logs and checkpoints (tests/data/bad/scenario_*.yaml, log_*.flog,
// ckpt_*.ckpt; the logs and checkpoints are written by make_bad_logs.py from
// the fuzz seeds, whose paths are relative to tests/fuzz/assets: the CLI runs
// there). Each is one line naming the file and the problem, exit 1, and
// nothing under the output's name.

const std::string kAssets = std::string(FULCRUM_SOURCE_DIR) + "/tests/fuzz/assets";

struct FileCase {
  std::string file;  // in tests/data/bad
  std::vector<std::string> culprits;
};
std::ostream& operator<<(std::ostream& o, const FileCase& c) { return o << c.file; }

std::string caseName(const std::string& file) {
  std::string n = file.substr(0, file.find('.'));  // fuzz/x.flog -> fuzz_x
  for (char& c : n)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return n;
}

const std::vector<FileCase> kScenarioCases = {
    {"scenario_robot_no_urdf.yaml", {"robot.urdf: missing"}},
    {"scenario_physics_dt_tiny.yaml", {"physics.dt", "at least 1e-06 s", "1e-08"}},
    {"scenario_physics_duration_steps.yaml", {"physics.duration", "more than 1e9 steps"}},
    {"scenario_sensors_key.yaml", {"sensors.gyroscope: unknown key"}},
    {"scenario_ground_kind.yaml", {"ground.kind", "'wavy'"}},
    {"scenario_contact_grid.yaml", {"contact.soles[0].grid[0]", "got 1"}},
    {"scenario_actuators_mode.yaml", {"actuators.joints.knee.mode", "'stepper'"}},
    {"scenario_commands_joint.yaml", {"commands[0].joint", "'knee' has no actuator"}},
    {"scenario_initial_limit.yaml", {"initial.joints.knee", "45 is outside the joint limits [-2, 2]"}},
    {"scenario_initial_nan.yaml", {"initial.joints.knee", "'.nan'"}},
    {"scenario_controller_sole.yaml", {"controller.balance.support[0].sole", "unknown sole 'toe'"}},
    {"scenario_motion_limit.yaml", {"motion", "joint 'knee'", "outside the joint limits"}},
    {"scenario_pushes_link.yaml", {"pushes[0].link", "unknown link 'head'"}},
    {"scenario_pushes_inf.yaml", {"pushes[0].force[0]", "'.inf'"}},
    {"scenario_outputs_signal.yaml", {"outputs.signals[1]", "'voltage'"}},
    {"scenario_metrics_kind.yaml", {"metrics.kind", "'quadruped'"}},
    {"scenario_top_key.yaml", {"physic: unknown key"}},
    {"scenario_not_mapping.yaml", {"expected a mapping, got a list"}},
    {"scenario_empty.yaml", {"scenario file is empty"}},
    {"scenario_syntax.yaml", {"invalid YAML", "line 4"}},
    // Found by fuzz_scenario: yaml-cpp's message held the newline it complained about.
    {"fuzz/scenario_escape_newline.yaml", {"invalid YAML", "unknown escape character: \\n"}},
    // Found by fuzz_scenario: a NUL in the model path broke the message into two lines.
    {"fuzz/scenario_nul_in_path.yaml", {"robot.urdf", "paper_pe", "ndulum.urdf: cannot open URDF file: no such file"}},
};

const std::vector<FileCase> kLogCases = {
    {"log_empty.flog", {"empty file, not a Fulcrum log"}},
    {"log_not_a_log.flog", {"not a Fulcrum log"}},
    {"log_truncated_prefix.flog", {"truncated in the prefix (20 bytes)"}},
    {"log_truncated_header.flog", {"truncated in the header"}},
    {"log_truncated_records.flog", {"truncated at record 7 of 40"}},
    {"log_version.flog", {"log format version 2", "reads version 1"}},
    {"log_header_not_json.flog", {"corrupt header: not valid JSON"}},
    {"log_planned_steps_float.flog", {"planned_steps is not an integer (1.5e+300)"}},
    {"log_start_step_negative.flog", {"start_step = -1 is outside [0, 1000000000]"}},
    {"log_record_size.flog", {"record_size differs"}},
    {"log_tampered_hash.flog", {"whole-run hash", "does not match"}},
    {"log_trailer_count.flog", {"corrupt trailer: it counts 41 records, the file holds 40"}},
    {"log_nan_wrench.flog", {"corrupt record 5 (step 6): ext.upper.fx = nan is not finite"}},
    {"log_model_hash.flog", {"model hash mismatch", "0x0123456789abcdef"}},
    // Found by fuzz_log: replay fed a non-finite recorded wrench to the World (uncaught exception).
    {"fuzz/log_nan_wrench.flog", {"corrupt record 16 (step 33): ext.upper.tx = nan is not finite"}},
};

const std::vector<FileCase> kCheckpointCases = {
    {"ckpt_empty.ckpt", {"not a Fulcrum checkpoint"}},
    {"ckpt_not_a_checkpoint.ckpt", {"not a Fulcrum checkpoint"}},
    {"ckpt_truncated.ckpt", {"truncated checkpoint (304 bytes)"}},
    {"ckpt_version.ckpt", {"checkpoint format version 3, this build reads version 4", "an older Fulcrum wrote it"}},
    {"ckpt_run_state.ckpt", {"corrupt checkpoint: run state layout 0x0123456789abcdef, not this build's"}},
    {"ckpt_checksum.ckpt", {"checksum mismatch"}},
    {"ckpt_huge_count.ckpt", {"a count of 4611686018427387904 runs past the end"}},
    {"ckpt_negative_step.ckpt", {"negative step"}},
    {"ckpt_nan_q.ckpt", {"q of base position x is not finite"}},
    {"ckpt_quaternion.ckpt", {"base quaternion norm 2 is not 1"}},
    {"ckpt_step_beyond.ckpt", {"checkpoint at step 1000000, beyond the scenario's 40 steps"}},
    {"ckpt_state_hash.ckpt", {"state hash", "the checkpoint says 0x0123456789abcdef"}},
    {"ckpt_other_model.ckpt", {"checkpoint taken with model hash"}},
};

bool emptyOrAbsent(const std::string& dir) {
  return !std::filesystem::exists(dir) || std::filesystem::is_empty(dir);
}

class BadScenarioFile : public ::testing::TestWithParam<FileCase> {};
TEST_P(BadScenarioFile, RunIsOneLineAndWritesNothing) {
  const std::string path = testData("bad/" + GetParam().file);
  ASSERT_TRUE(std::filesystem::exists(path)) << path;
  const std::string out = scratchFile("never_run");
  const std::string name = path.substr(path.rfind('/') + 1);  // scenarios are named by file name
  expectOneLineError(runCli({"run", path, "--out", out}), 1, name, GetParam().culprits);
  EXPECT_TRUE(emptyOrAbsent(out));
}
INSTANTIATE_TEST_SUITE_P(Fixtures, BadScenarioFile, ::testing::ValuesIn(kScenarioCases),
                         [](const auto& info) { return caseName(info.param.file); });

class BadLogFile : public ::testing::TestWithParam<FileCase> {};
TEST_P(BadLogFile, ReplayAndLogCsvAreOneLineAndWriteNothing) {
  const std::string path = testData("bad/" + GetParam().file);
  ASSERT_TRUE(std::filesystem::exists(path)) << path;
  expectOneLineError(runCli({"replay", path}, 120, kAssets), 1, path, GetParam().culprits);
  // log-csv reads the log only: the defects that replay finds (a wrench, the
  // model) are not its business; the others are the same line.
  const std::string csv = scratchFile("never.csv");
  const CliRun r = runCli({"log-csv", path, "--output", csv}, 120, kAssets);
  const bool replay_only = GetParam().file.find("wrench") != std::string::npos ||
                           GetParam().file.find("model_hash") != std::string::npos;
  if (replay_only) {
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_TRUE(std::filesystem::exists(csv));
  } else {
    expectOneLineError(r, 1, path, GetParam().culprits);
    EXPECT_FALSE(std::filesystem::exists(csv));
  }
}
INSTANTIATE_TEST_SUITE_P(Fixtures, BadLogFile, ::testing::ValuesIn(kLogCases),
                         [](const auto& info) { return caseName(info.param.file); });

class BadCheckpointFile : public ::testing::TestWithParam<FileCase> {};
TEST_P(BadCheckpointFile, ResumeIsOneLineAndWritesNothing) {
  const std::string path = testData("bad/" + GetParam().file);
  ASSERT_TRUE(std::filesystem::exists(path)) << path;
  const std::string out = scratchFile("never_resumed");
  expectOneLineError(runCli({"run", "pendulum.yaml", "--resume", path, "--out", out}, 120, kAssets), 1, path,
                     GetParam().culprits);
  EXPECT_TRUE(emptyOrAbsent(out));
}
INSTANTIATE_TEST_SUITE_P(Fixtures, BadCheckpointFile, ::testing::ValuesIn(kCheckpointCases),
                         [](const auto& info) { return caseName(info.param.file); });

// The good counterparts: the seeds the bad files were made from replay and resume.
TEST(BadCorpus, TheSeedsTheBadFilesComeFromAreGood) {
  const std::string seeds = std::string(FULCRUM_SOURCE_DIR) + "/tests/fuzz/corpus/";
  CliRun r = runCli({"replay", seeds + "log/pendulum.flog"}, 120, kAssets);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out.rfind("identical: 40 steps", 0), 0u) << r.out;
  const std::string out = scratchFile("resumed");
  r = runCli({"run", "pendulum.yaml", "--resume", seeds + "checkpoint/pendulum_20.ckpt", "--out", out, "--quiet"}, 120,
             kAssets);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(out + "/run.flog"));
  const std::string out2 = scratchFile("resumed_with_run_state");
  r = runCli({"run", "pendulum.yaml", "--resume", seeds + "checkpoint/pendulum_run_20.ckpt", "--out", out2, "--quiet"},
             120, kAssets);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(out2 + "/summary.json"));
}

// A log larger than the reader's limit (1 TiB; a sparse file, no disk used)
// is refused before anything is read.
TEST(BadCorpus, OversizedLogIsRefusedUnread) {
  const std::string path = scratchFile("huge.flog");
  {
    std::ofstream(path, std::ios::binary) << "FULCRLOG";
  }
  std::error_code ec;
  std::filesystem::resize_file(path, (1ULL << 40) + 1, ec);
  if (ec) GTEST_SKIP() << "cannot make a sparse 1 TiB file here: " << ec.message();
  expectOneLineError(runCli({"replay", path}), 1, path, {"larger than the reader's limit of 1099511627776 bytes"});
  std::filesystem::remove(path);
}

// Every file of tests/data/bad (and bad/fuzz) is one of the cases above, so
// a new bad input cannot be added without saying what its error must name.
TEST(BadCorpus, EveryFileIsACase) {
  std::set<std::string> known;
  for (const auto& c : kUrdfCases) known.insert(c.file);
  for (const auto& c : kInputCases) known.insert(c.file);
  for (const auto& c : kScenarioCases) known.insert(c.file);
  for (const auto& c : kLogCases) known.insert(c.file);
  for (const auto& c : kCheckpointCases) known.insert(c.file);
  const std::filesystem::path dir = testData("bad");
  int files = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    const std::string rel = std::filesystem::relative(e.path(), dir).string();
    if (rel == "make_bad_logs.py" || rel == "README.md") continue;
    ++files;
    EXPECT_TRUE(known.count(rel)) << rel << " is in tests/data/bad but not a case of tests/bad_input_test.cpp";
  }
  EXPECT_GE(files, 100);
}

}  // namespace
}  // namespace fulcrum::test
