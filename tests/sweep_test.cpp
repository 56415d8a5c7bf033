// Sweeps (scenario/sweep.h, docs/sweeps.md): the sweep file and its errors,
// the variants' values (lists, ranges, seeded draws, product and zip), rows
// independent of the thread count and order, a diverging variant as a row,
// and `fulcrum sweep` (jobs 1 = jobs 2 byte for byte but the wall time; killed
// half-way and resumed = uninterrupted; --logs replayable).
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <algorithm>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "cli_run.h"
#include "fulcrum/io/log.h"
#include "fulcrum/scenario/sweep.h"
#include "test_util.h"

namespace fulcrum::test {
namespace {

namespace fs = std::filesystem;
using namespace fulcrum::scenario;

const std::string kGrid = testData("sweeps/pendulum_grid.yaml");

// results.csv without its last column (wall_time_s), the one that differs between runs.
std::string withoutWallTime(const std::string& csv) {
  std::string out;
  std::size_t pos = 0;
  while (pos < csv.size()) {
    std::size_t nl = csv.find('\n', pos);
    if (nl == std::string::npos) nl = csv.size();
    const std::string line = csv.substr(pos, nl - pos);
    out += line.substr(0, line.rfind(',')) + "\n";
    pos = nl + 1;
  }
  return out;
}

std::string sweepError(const std::string& yaml) {
  try {
    parseSweepText(yaml, "bad.yaml", testData("sweeps"));
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(SweepFile, GridValuesOrderAndHeader) {
  const SweepSpec sp = loadSweep(kGrid);
  ASSERT_EQ(sp.params.size(), 3u);
  EXPECT_EQ(sp.count, 12u);
  EXPECT_EQ(sp.params[0].values, (std::vector<std::string>{"0", "10", "20"}));
  EXPECT_EQ(sp.params[1].values, (std::vector<std::string>{"0.5", "2"}));
  EXPECT_EQ(csvHeader(sp), "index,ground.amplitude_deg,ground.frequency_hz,controller.balance.kind,fell,foot_lift_time_s,"
                           "torque_rms_error,fell_reason,state_hash,error,wall_time_s\n");
  // The product: the last parameter varies fastest.
  EXPECT_EQ(variantChoice(sp, 0), (std::vector<std::size_t>{0, 0, 0}));
  EXPECT_EQ(variantChoice(sp, 1), (std::vector<std::size_t>{0, 0, 1}));
  EXPECT_EQ(variantChoice(sp, 2), (std::vector<std::size_t>{0, 1, 0}));
  EXPECT_EQ(variantChoice(sp, 11), (std::vector<std::size_t>{2, 1, 1}));
  const ScenarioSpec v = variantScenario(sp, 11);
  EXPECT_EQ(v.ground.amplitude_deg, 20.0);
  EXPECT_EQ(v.ground.frequency_hz, 2.0);
  EXPECT_EQ(v.balance->kind, control::TorqueController::TwoDof);
  EXPECT_EQ(v.duration, 0.5);
  EXPECT_EQ(v.name, "pendulum_moving_floor_2dof");
  EXPECT_EQ(variantScenario(sp, 0).balance->kind, control::TorqueController::OneDof);
}

TEST(SweepFile, RangeRoundsToTwelveDigits) {
  const SweepSpec sp = parseSweepText("base: ../../../scenarios/pendulum_moving_floor_2dof.yaml\n"
                                      "parameters: [{key: ground.frequency_hz, range: {start: 0.1, stop: 0.5, step: 0.1}}]\n"
                                      "metrics: [fell]\n", "r.yaml", testData("sweeps"));
  EXPECT_EQ(sp.params[0].values, (std::vector<std::string>{"0.1", "0.2", "0.3", "0.4", "0.5"}));
}

// The draws are std::mt19937_64 (fixed by the standard) with our own mapping.
TEST(SweepFile, SeededDrawsAreTheDocumentedOnes) {
  const SweepSpec sp = loadSweep(testData("sweeps/random_zip.yaml"));
  ASSERT_EQ(sp.params.size(), 3u);
  EXPECT_EQ(sp.count, 8u);  // zip of 4 and 4, times 2
  std::mt19937_64 g(7);
  for (int k = 0; k < 4; ++k) {
    const double u = static_cast<double>(g() >> 11) * 0x1.0p-53;
    EXPECT_EQ(sp.params[0].values[k], io::shortest(20.0 * u));
  }
  std::mt19937_64 h(8);
  for (int k = 0; k < 4; ++k) {
    const double u1 = 1.0 - static_cast<double>(h() >> 11) * 0x1.0p-53;
    const double u2 = static_cast<double>(h() >> 11) * 0x1.0p-53;
    EXPECT_EQ(sp.params[1].values[k], io::shortest(1.0 + 0.1 * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2)));
  }
  std::mt19937_64 s(9);
  for (int k = 0; k < 2; ++k) {
    const double u = static_cast<double>(s() >> 11) * 0x1.0p-53;
    EXPECT_EQ(sp.params[2].values[k], io::shortest(1.0 + std::floor(u * 1000.0)));
  }
  // Zipped: variant 2k and 2k+1 share the k-th amplitude and frequency.
  EXPECT_EQ(variantChoice(sp, 5), (std::vector<std::size_t>{2, 2, 1}));
  // The same file, the same values (no hidden state between parses).
  EXPECT_EQ(loadSweep(testData("sweeps/random_zip.yaml")).params[1].values, sp.params[1].values);
}

TEST(SweepFile, BadFilesNameTheKey) {
  const std::string base = "base: ../../../scenarios/pendulum_moving_floor_2dof.yaml\n";
  struct Case {
    std::string yaml, expect;
  } cases[] = {
      {base + "parameters: [{key: ground.amplitude_degg, values: [1]}]\nmetrics: [fell]\n",
       "bad.yaml: ground.amplitude_degg = 1: ground.amplitude_degg: unknown key"},
      {base + "parameters: [{key: ground.amplitude_deg, values: [1, abc]}]\nmetrics: [fell]\n",
       "bad.yaml: ground.amplitude_deg = abc: ground.amplitude_deg: expected a finite number, got 'abc'"},
      {base + "parameters: [{key: ground.amplitude_deg, range: {start: 5, stop: 1, step: 1}}]\nmetrics: [fell]\n",
       "bad.yaml: parameters[0].range: empty range (stop 1 < start 5)"},
      {base + "parameters: [{key: ground.amplitude_deg, range: {start: 0, stop: 1, step: 0}}]\nmetrics: [fell]\n",
       "bad.yaml: parameters[0].range.step: expected a number > 0, got 0"},
      {base + "parameters:\n  - key: pushes[0].impulse\n    values: [1]\nmetrics: [fell]\n",
       "bad.yaml: pushes[0].impulse = 1: pushes[0].impulse: the base scenario has no pushes"},
      {base + "parameters: [{key: ground.amplitude_deg, values: []}]\nmetrics: [fell]\n",
       "bad.yaml: parameters[0].values: expected a non-empty list"},
      {base + "parameters: [{key: ground.amplitude_deg, values: [1]}]\nmetrics: [fel]\n",
       "bad.yaml: metrics[0]: unknown metric 'fel'"},
      {base + "parameters: [{zip: [{key: ground.amplitude_deg, values: [1, 2]}, {key: ground.frequency_hz, values: [1]}]}]\n"
              "metrics: [fell]\n",
       "bad.yaml: ground.frequency_hz: zipped with ground.amplitude_deg: 1 values, expected 2"},
      {base + "parameters: [{key: ground.amplitude_deg, random: uniform, low: 0, count: 3, seed: 1}]\nmetrics: [fell]\n",
       "bad.yaml: parameters[0].high: missing"},
      {base + "parameters: [{key: ground.amplitude_deg, values: [1]}]\nmetrics: [fell]\ncombine: cross\n",
       "bad.yaml: combine: expected 'product' or 'zip', got 'cross'"},
      {"base: nothere.yaml\nparameters: [{key: ground.amplitude_deg, values: [1]}]\nmetrics: [fell]\n",
       "bad.yaml: base: cannot read the scenario"},
      {base + "parameters: [{key: 'ground..x', values: [1]}]\nmetrics: [fell]\n", "bad.yaml: ground..x: bad key path"},
  };
  for (const Case& c : cases) {
    const std::string e = sweepError(c.yaml);
    EXPECT_EQ(e.rfind(c.expect, 0), 0u) << "got: " << e << "\nwanted it to start with: " << c.expect;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  }
}

TEST(SweepFile, MaxVariantsNeedsYes) {
  const SweepSpec sp = parseSweepText("base: ../../../scenarios/pendulum_moving_floor_2dof.yaml\nmax_variants: 5\n"
                                      "parameters: [{key: ground.amplitude_deg, range: {start: 0, stop: 9, step: 1}}]\n"
                                      "metrics: [fell]\n", "big.yaml", testData("sweeps"));
  EXPECT_EQ(sp.count, 10u);
  try {
    checkVariantCount(sp, false);
    ADD_FAILURE() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_STREQ(e.what(), "big.yaml: max_variants: the sweep has 10 variants, more than max_variants = 5 "
                           "(raise max_variants or pass --yes)");
  }
  EXPECT_NO_THROW(checkVariantCount(sp, true));
}

// A variant is the base scenario with the values edited in, nothing else: a
// one-variant sweep to the 1DOF file's values gives the 1DOF file's state hash.
TEST(SweepRun, VariantEqualsTheEquivalentScenarioFile) {
  const SweepSpec sp = parseSweepText("base: ../../../scenarios/pendulum_moving_floor_2dof.yaml\n"
                                      "set: {physics.duration: 0.25}\n"
                                      "parameters: [{key: controller.balance.kind, values: [1dof, 2dof]}]\n"
                                      "metrics: [foot_lift_time_s]\n", "one.yaml", testData("sweeps"));
  const std::vector<SweepRow> rows = runVariants(sp, {0, 1}, 1);
  for (const char* which : {"1dof", "2dof"}) {
    ScenarioSpec s = loadScenario(std::string(FULCRUM_SOURCE_DIR) + "/scenarios/pendulum_moving_floor_" + which + ".yaml");
    setDuration(s, 0.25);
    const RunResult r = runScenarioMetrics(s);
    const SweepRow& row = rows[std::string(which) == "1dof" ? 0 : 1];
    EXPECT_EQ(row.state_hash, r.state_hash) << which;
    EXPECT_EQ(row.steps, 1000);
    EXPECT_TRUE(row.error.empty()) << row.error;
  }
  EXPECT_NE(rows[0].state_hash, rows[1].state_hash);
}

TEST(SweepRun, RowsDoNotDependOnThreadsOrOrder) {
  const SweepSpec sp = loadSweep(kGrid);
  std::vector<std::size_t> all, reversed;
  for (std::size_t i = 0; i < sp.count; ++i) all.push_back(i);
  reversed.assign(all.rbegin(), all.rend());
  auto text = [](const std::vector<SweepRow>& rows) {
    std::string s;
    for (const SweepRow& r : rows) s += withoutWallTime(csvLine(r));
    return s;
  };
  const std::vector<SweepRow> one = runVariants(sp, all, 1);
  const std::string t1 = text(one);
  EXPECT_EQ(text(runVariants(sp, all, 2)), t1);
  EXPECT_EQ(text(runVariants(sp, all, 5)), t1);
  std::vector<SweepRow> back = runVariants(sp, reversed, 3);
  std::reverse(back.begin(), back.end());
  EXPECT_EQ(text(back), t1);
  // The rows are real runs: 2000 steps each, distinct states, metrics filled.
  // On a floor that does not tilt (amplitude 0) the frequency changes nothing.
  std::set<std::string> hashes;
  for (const SweepRow& r : one) {
    EXPECT_EQ(r.steps, 2000);
    EXPECT_TRUE(r.error.empty()) << r.error;
    EXPECT_EQ(r.metrics[0], "false");
    EXPECT_FALSE(r.metrics[2].empty());
    if (r.values[0] != "0") hashes.insert(r.state_hash);
  }
  EXPECT_EQ(hashes.size(), 8u);
  EXPECT_EQ(one[0].state_hash, one[2].state_hash);  // 1dof at 0.5 Hz and 2 Hz
  EXPECT_EQ(one[1].state_hash, one[3].state_hash);  // 2dof
  EXPECT_NE(one[0].state_hash, one[1].state_hash);
  // `done` sees the rows in order.
  std::vector<std::size_t> seen;
  runVariants(sp, {3, 1, 7}, 2, [&](const SweepRow& r) { seen.push_back(r.index); });
  EXPECT_EQ(seen, (std::vector<std::size_t>{3, 1, 7}));
}

TEST(SweepRun, DivergingVariantIsARow) {
  const SweepSpec sp = loadSweep(testData("sweeps/diverge.yaml"));
  const std::vector<SweepRow> rows = runVariants(sp, {0, 1, 2}, 2);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_TRUE(rows[0].error.empty()) << rows[0].error;
  EXPECT_TRUE(rows[2].error.empty()) << rows[2].error;
  EXPECT_FALSE(rows[1].error.empty());
  EXPECT_EQ(rows[1].metrics[0], "true");
  EXPECT_EQ(rows[1].metrics[1], "diverged");
  EXPECT_EQ(rows[0].metrics[1], "");  // null: did not fall
  EXPECT_EQ(rows[0].metrics[2], "40");  // 0.01 s at the default dt 0.00025
  EXPECT_EQ(csvLine(rows[1]).find('\n'), csvLine(rows[1]).size() - 1);
}

// The inputs bundle (docs/sweeps.md): a sweep parsed with sealed in-memory
// files reads nothing from disk and gives the rows and the inputs hash of
// those bytes, whatever the files at the same paths hold.
TEST(SweepInputs, RowsComeFromTheInMemoryFiles) {
  const SweepSpec disk = loadSweep(kGrid);
  const InputFiles files = sweepInputFiles(disk);
  const std::vector<std::string> models = sweepModelPaths(disk);
  ASSERT_EQ(models.size(), 1u);
  const std::string urdf_path = models[0];
  EXPECT_EQ(fs::path(urdf_path).filename(), "paper_pendulum.urdf");
  ASSERT_EQ(files.files.size(), 2u);  // the base scenario and its URDF, sorted by path
  EXPECT_LT(files.files[0].first, files.files[1].first);
  ASSERT_NE(files.find(disk.base_path), nullptr);
  EXPECT_EQ(*files.find(disk.base_path), disk.base_text);
  ASSERT_NE(files.find(urdf_path), nullptr);
  EXPECT_EQ(*files.find(urdf_path), readWhole(urdf_path));
  const std::string dir = fs::path(disk.path).parent_path().string();
  auto parse = [&](const InputFiles& f) {
    auto sealed = std::make_shared<InputFiles>(f);
    sealed->sealed = true;
    return parseSweepText(disk.text, disk.source, dir, true, sealed);
  };
  auto line = [](const SweepRow& r) { return withoutWallTime(csvLine(r)); };
  const SweepSpec same = parse(files);
  EXPECT_EQ(sweepInputsHash(same), sweepInputsHash(disk));
  EXPECT_EQ(sweepInputsRecord(same), sweepInputsRecord(disk));
  for (std::size_t i : {0u, 5u, 11u}) EXPECT_EQ(line(runVariant(same, i)), line(runVariant(disk, i)));
  // Other bytes at the same path (the upper link 12 -> 13 kg): another hash, other rows.
  InputFiles heavier = files;
  std::string urdf = *files.find(urdf_path);
  const std::string mass = "<mass value=\"12.0\"/>";
  ASSERT_NE(urdf.find(mass), std::string::npos);
  urdf.replace(urdf.find(mass), mass.size(), "<mass value=\"13.0\"/>");
  heavier.put(urdf_path, urdf);
  ASSERT_EQ(heavier.files.size(), 2u);
  const SweepSpec other = parse(heavier);
  EXPECT_NE(sweepInputsHash(other), sweepInputsHash(disk));
  const SweepRow heavy = runVariant(other, 11), light = runVariant(disk, 11);
  EXPECT_TRUE(heavy.error.empty()) << heavy.error;
  EXPECT_NE(heavy.state_hash, light.state_hash);
  // Sealed without the URDF: the row's error names it (the file on disk is not opened).
  InputFiles no_urdf;
  no_urdf.put(disk.base_path, disk.base_text);
  const SweepSpec missing = parse(no_urdf);
  const SweepRow r = runVariant(missing, 0);
  EXPECT_NE(r.error.find(urdf_path + ": cannot open URDF file: not among the in-memory input files"), std::string::npos)
      << r.error;
  EXPECT_THROW(sweepInputsHash(missing), ScenarioError);
  // Sealed without the base scenario: the sweep's base: is an error of the file.
  try {
    parse(InputFiles{});
    ADD_FAILURE() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("pendulum_grid.yaml: base: cannot read the scenario '" + disk.base_path + "'"),
              std::string::npos)
        << e.what();
  }
}

// pushes[i].impulse and direction_deg (docs/scenarios.md, "pushes"): the
// force is impulse / duration along the direction; force and impulse together
// are refused.
TEST(PushByImpulse, ForceFromImpulseAndDirection) {
  const std::string head = "robot: {urdf: " + std::string(FULCRUM_SOURCE_DIR) + "/robots/models/paper_pendulum.urdf}\n";
  const ScenarioSpec s = parseScenarioText(head + "pushes: [{t: 1, duration: 0.01, link: foot, impulse: 2, direction_deg: 90}]\n",
                                           "p.yaml", ".");
  ASSERT_EQ(s.pushes.size(), 1u);
  EXPECT_EQ(s.pushes[0].force.y(), 200.0);
  EXPECT_EQ(s.pushes[0].force.x(), std::cos(M_PI / 2) * 200.0);
  EXPECT_EQ(s.pushes[0].force.z(), 0.0);
  const ScenarioSpec d = parseScenarioText(head + "pushes: [{t: 1, duration: 0.5, link: foot, impulse: 3}]\n", "p.yaml", ".");
  EXPECT_EQ(d.pushes[0].force, Vec3(6.0, 0.0, 0.0));
  for (const auto& [yaml, want] : std::vector<std::pair<std::string, std::string>>{
           {"pushes: [{t: 1, link: foot, impulse: 2, force: [1, 0, 0]}]\n",
            "p.yaml: pushes[0].impulse: give either force or impulse (with direction_deg), not both"},
           {"pushes: [{t: 1, link: foot, direction_deg: 30}]\n", "p.yaml: pushes[0].impulse: missing"},
           {"pushes: [{t: 1, link: foot, impulse: -1}]\n", "p.yaml: pushes[0].impulse: expected a number >= 0, got -1"}}) {
    try {
      parseScenarioText(head + yaml, "p.yaml", ".");
      ADD_FAILURE() << "no error for " << yaml;
    } catch (const ScenarioError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(want, 0), 0u) << e.what();
    }
  }
}

// ---- the command -----------------------------------------------------------

TEST(SweepCli, JobsOneAndTwoWriteTheSameFile) {
  const std::string a = scratchFile("j1"), b = scratchFile("j2");
  const CliRun r1 = runCli({"sweep", kGrid, "--out", a, "--jobs", "1"});
  const CliRun r2 = runCli({"sweep", kGrid, "--out", b, "--jobs", "2"});
  ASSERT_TRUE(r1.exited && r1.status == 0) << r1.err;
  ASSERT_TRUE(r2.exited && r2.status == 0) << r2.err;
  const std::string c1 = readWhole(a + "/results.csv"), c2 = readWhole(b + "/results.csv");
  EXPECT_EQ(std::count(c1.begin(), c1.end(), '\n'), 13);
  EXPECT_EQ(withoutWallTime(c1), withoutWallTime(c2));
  EXPECT_FALSE(fs::exists(a + "/results.csv.partial"));
  // The file's rows are the library's.
  const SweepSpec sp = loadSweep(kGrid);
  std::string lib = csvHeader(sp);
  for (const SweepRow& r : runVariants(sp, {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11}, 2)) lib += csvLine(r);
  EXPECT_EQ(withoutWallTime(c1), withoutWallTime(lib));
  EXPECT_NE(r1.out.find("12 variants (12 run now, 0 with an error)"), std::string::npos) << r1.out;
}

TEST(SweepCli, BadSweepIsOneLineAndNoResults) {
  const std::string f = writeScratch("bad_sweep.yaml", "base: " + std::string(FULCRUM_SOURCE_DIR) +
                                                          "/scenarios/pendulum_moving_floor_2dof.yaml\n"
                                                          "parameters: [{key: ground.amplitude_deg, values: [x1]}]\n"
                                                          "metrics: [fell]\n");
  const std::string out = scratchFile("bad_out");
  const CliRun r = runCli({"sweep", f, "--out", out});
  EXPECT_TRUE(r.exited && r.status == 1);
  ASSERT_EQ(r.errLines().size(), 1u) << r.err;
  EXPECT_NE(r.err.find("bad_sweep.yaml: ground.amplitude_deg = x1:"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out + "/results.csv"));
  const std::string big = writeScratch("big_sweep.yaml", "base: " + std::string(FULCRUM_SOURCE_DIR) +
                                                             "/scenarios/pendulum_moving_floor_2dof.yaml\nmax_variants: 2\n"
                                                             "parameters: [{key: ground.amplitude_deg, values: [1, 2, 3]}]\n"
                                                             "metrics: [fell]\n");
  const CliRun r2 = runCli({"sweep", big, "--out", out});
  EXPECT_TRUE(r2.exited && r2.status == 1);
  EXPECT_NE(r2.err.find("more than max_variants = 2 (raise max_variants or pass --yes)"), std::string::npos) << r2.err;
}

// Killed with SIGKILL half-way, then --resume: the file equals an uninterrupted run's.
TEST(SweepCli, KilledHalfWayAndResumed) {
  const std::string sweep = testData("sweeps/pendulum_resume.yaml");
  const std::string full = scratchFile("full"), cut = scratchFile("cut");
  const CliRun r0 = runCli({"sweep", sweep, "--out", full, "--jobs", "2", "--quiet"});
  ASSERT_TRUE(r0.exited && r0.status == 0) << r0.err;
  const std::string want = readWhole(full + "/results.csv");
  const std::size_t total = static_cast<std::size_t>(std::count(want.begin(), want.end(), '\n')) - 1;
  ASSERT_EQ(total, 48u);

  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::execl(FULCRUM_CLI, FULCRUM_CLI, "sweep", sweep.c_str(), "--out", cut.c_str(), "--jobs", "2", "--quiet",
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  const std::string part = cut + "/results.csv.partial";
  std::size_t rows_at_kill = 0;
  for (int k = 0; k < 6000; ++k) {  // up to 60 s
    const std::string t = readWhole(part);
    rows_at_kill = static_cast<std::size_t>(std::count(t.begin(), t.end(), '\n'));
    if (rows_at_kill >= 1 + total / 3) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ::kill(pid, SIGKILL);
  int st = 0;
  ::waitpid(pid, &st, 0);
  ASSERT_TRUE(WIFSIGNALED(st)) << "the sweep ended before it was killed";
  ASSERT_FALSE(fs::exists(cut + "/results.csv"));
  const std::string before = readWhole(part);
  const std::size_t complete = static_cast<std::size_t>(std::count(before.begin(), before.end(), '\n')) - 1;
  EXPECT_LT(complete, total);
  // A row cut in the middle of its write is dropped on resume.
  std::ofstream(part, std::ios::app) << complete << ",12,0.5";
  const CliRun r1 = runCli({"sweep", sweep, "--out", cut, "--jobs", "2", "--resume"});
  ASSERT_TRUE(r1.exited && r1.status == 0) << r1.err;
  EXPECT_NE(r1.out.find("48 variants (" + std::to_string(total - complete) + " run now"), std::string::npos) << r1.out;
  const std::string got = readWhole(cut + "/results.csv");
  EXPECT_EQ(withoutWallTime(got), withoutWallTime(want));
  // The rows kept from before the kill are byte for byte those written then.
  EXPECT_EQ(got.compare(0, before.rfind('\n') + 1, before, 0, before.rfind('\n') + 1), 0);
  // Resuming a complete sweep does nothing.
  const CliRun r2 = runCli({"sweep", sweep, "--out", cut, "--resume"});
  ASSERT_TRUE(r2.exited && r2.status == 0) << r2.err;
  EXPECT_EQ(readWhole(cut + "/results.csv"), got);
}

TEST(SweepCli, ResumeRefusesAnotherSweepsFile) {
  const std::string out = scratchFile("other");
  fs::create_directories(out);
  std::ofstream(out + "/results.csv.partial") << "index,something,else\n0,1,2\n";
  std::ofstream(out + "/results.inputs")
      << "fulcrum sweep inputs " << fulcrum::io::hex64(sweepInputsHash(loadSweep(kGrid))) << "\n";
  const CliRun r = runCli({"sweep", kGrid, "--out", out, "--resume"});
  EXPECT_TRUE(r.exited && r.status == 1);
  EXPECT_NE(r.err.find("results.csv.partial: its header is not this sweep's"), std::string::npos) << r.err;
}

// --resume refuses rows that came from other inputs: a random parameter's
// seed, a range's step, or the base scenario's dt changed since (the hash of
// the sweep text, the base scenario and the model bytes in DIR/results.inputs),
// for a complete results.csv and for a partial one. Unchanged, it resumes.
TEST(SweepCli, ResumeRefusesRowsOfOtherInputs) {
  const std::string dir = scratchFile("inputs");
  fs::create_directories(dir);
  std::string base = readWhole(std::string(FULCRUM_SOURCE_DIR) + "/scenarios/pendulum_moving_floor_2dof.yaml");
  const std::string rel = "urdf: ../robots/models/paper_pendulum.urdf";
  ASSERT_NE(base.find(rel), std::string::npos);
  base.replace(base.find(rel), rel.size(), "urdf: " + std::string(FULCRUM_SOURCE_DIR) + "/robots/models/paper_pendulum.urdf");
  ASSERT_NE(base.find("dt: 0.00025"), std::string::npos);
  const std::string sweep_text =
      "base: base.yaml\nset: {physics.duration: 0.02}\nparameters:\n"
      "  - {key: ground.amplitude_deg, range: {start: 0, stop: 4, step: 4}}\n"
      "  - {key: sensors.noise.seed, random: integer, low: 1, high: 1000, count: 2, seed: 9}\n"
      "metrics: [foot_lift_time_s]\n";
  auto write = [&](const std::string& sweep, const std::string& scenario) {
    std::ofstream(dir + "/sweep.yaml") << sweep;
    std::ofstream(dir + "/base.yaml") << scenario;
  };
  auto replaced = [](std::string t, const std::string& a, const std::string& b) {
    t.replace(t.find(a), a.size(), b);
    return t;
  };
  const std::string out = dir + "/out";
  write(sweep_text, base);
  const CliRun r0 = runCli({"sweep", dir + "/sweep.yaml", "--out", out, "--quiet"});
  ASSERT_TRUE(r0.exited && r0.status == 0) << r0.err;
  const std::string results = readWhole(out + "/results.csv");
  ASSERT_EQ(std::count(results.begin(), results.end(), '\n'), 5);  // header + 2 x 2 variants
  const CliRun same = runCli({"sweep", dir + "/sweep.yaml", "--out", out, "--resume"});
  EXPECT_EQ(same.status, 0) << same.err;
  EXPECT_NE(same.out.find("is complete (4 variants)"), std::string::npos) << same.out;

  const std::vector<std::pair<std::string, std::string>> changes = {
      {replaced(sweep_text, "seed: 9", "seed: 10"), base},
      {replaced(sweep_text, "step: 4", "step: 2"), base},
      {sweep_text, replaced(base, "dt: 0.00025", "dt: 0.0002")}};
  for (bool partial : {false, true}) {
    if (partial) {
      // Two complete rows of the first run as a partial file.
      std::size_t at = 0;
      for (int k = 0; k < 3; ++k) at = results.find('\n', at) + 1;
      fs::remove(out + "/results.csv");
      std::ofstream(out + "/results.csv.partial") << results.substr(0, at);
    }
    for (std::size_t c = 0; c < changes.size(); ++c) {
      SCOPED_TRACE("change " + std::to_string(c) + (partial ? ", partial file" : ", complete file"));
      write(changes[c].first, changes[c].second);
      const CliRun r = runCli({"sweep", dir + "/sweep.yaml", "--out", out, "--resume"});
      EXPECT_TRUE(r.exited && r.status == 1) << r.out << r.err;
      EXPECT_NE(r.err.find(partial ? "results.csv.partial: its rows come from other inputs"
                                   : "results.csv: its rows come from other inputs"),
                std::string::npos)
          << r.err;
      EXPECT_NE(r.err.find("the sweep file, the base scenario or its model changed"), std::string::npos) << r.err;
    }
  }
  // Back to the inputs of the rows: the partial file resumes to the first run's results.
  write(sweep_text, base);
  const CliRun r1 = runCli({"sweep", dir + "/sweep.yaml", "--out", out, "--resume", "--quiet"});
  ASSERT_EQ(r1.status, 0) << r1.err;
  EXPECT_EQ(withoutWallTime(readWhole(out + "/results.csv")), withoutWallTime(results));
}

TEST(SweepCli, LogsReplay) {
  const std::string out = scratchFile("logs");
  const CliRun r = runCli({"sweep", kGrid, "--out", out, "--logs", "--quiet"});
  ASSERT_TRUE(r.exited && r.status == 0) << r.err;
  const std::string log = out + "/logs/variant_000007.flog";
  ASSERT_TRUE(fs::exists(log));
  const CliRun rep = runCli({"replay", log});
  ASSERT_TRUE(rep.exited && rep.status == 0) << rep.err;
  EXPECT_NE(rep.out.find("identical: 2000 steps"), std::string::npos) << rep.out;
}

}  // namespace
}  // namespace fulcrum::test
