// Simulation logs, replay, checkpoints and the low-level YAML scenarios (docs/logs.md):
// determinism in one process and across processes, bit-exact replay and its
// detection of a one-bit change, checkpoint/restore (in process and in a fresh
// process), the divergence guard's complete log, atomic writes, CSV export
// checked against an in-process run, logs of JSON scenarios (log format 1) refused,
// and bad logs / scenarios / models.
// Fixtures: tests/data/sim/ (they use robots/models/pendulum_foot.urdf).
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_run.h"
#include "fulcrum/io/log.h"
#include "fulcrum/scenario/replay.h"
#include "fulcrum/scenario/scenario.h"
#include "fulcrum/robots/urdf_loader.h"
#include "test_util.h"

namespace fulcrum::test {
namespace {

namespace fs = std::filesystem;
using namespace fulcrum::sim;
using namespace fulcrum::io;
using fulcrum::scenario::Runner;
using fulcrum::scenario::ScenarioError;
using fulcrum::scenario::ScenarioSpec;
using fulcrum::scenario::loadScenario;
using fulcrum::scenario::parseScenarioText;
using ojson = nlohmann::ordered_json;

const std::string kBundled = std::string(FULCRUM_SOURCE_DIR) + "/robots/models/pendulum_foot.urdf";
const std::string kStand = testData("sim/stand.yaml");
const std::string kTilting = testData("sim/tilting_rk4.yaml");
const std::string kScripted = testData("sim/scripted_fixed.yaml");
const std::string kDiverge = testData("sim/diverge.yaml");

// ---- helpers (independent of the code under test) --------------------------------

std::string hexOf(std::uint64_t x) {
  char b[24];
  std::snprintf(b, sizeof b, "0x%016llx", static_cast<unsigned long long>(x));
  return b;
}

std::string shortestText(double x) {
  char b[64];
  const auto r = std::to_chars(b, b + sizeof b, x);
  return std::string(b, r.ptr);
}

std::uint64_t bitsOf(double x) {
  std::uint64_t u;
  std::memcpy(&u, &x, 8);
  return u;
}

void writeBytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, sep);) out.push_back(item);
  return out;
}

// One stderr line "fulcrum: error: ..." with every culprit, exit `status`.
void expectOneLineError(const CliRun& r, int status, const std::vector<std::string>& culprits) {
  ASSERT_TRUE(r.exited) << "killed by signal " << r.signal << "; stderr: " << r.err;
  EXPECT_EQ(r.status, status) << r.err;
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "not one line:\n" << r.err;
  EXPECT_EQ(r.err.rfind("fulcrum: error: ", 0), 0u) << r.err;
  for (const std::string& c : culprits) EXPECT_NE(r.err.find(c), std::string::npos) << "'" << c << "' not in: " << r.err;
}

// Replaces the first occurrence of `from` in a text (the edit must apply).
std::string edited(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "'" << from << "' not in the fixture";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// A copy of a fixture scenario in the scratch folder, with the URDF path made
// absolute (or replaced) and an edit applied to its YAML text.
std::string scenarioCopy(const std::string& fixture, const std::string& from = "", const std::string& to = "",
                         const std::string& model = kBundled) {
  std::string text = edited(readWhole(fixture), "../../../robots/models/pendulum_foot.urdf", model);
  if (!from.empty()) text = edited(text, from, to);
  return writeScratch("scenario.yaml", text);
}

// Runs `fulcrum run SCENARIO --out DIR ARGS...` and expects success.
CliRun runOk(const std::string& scenario, const std::string& dir, const std::vector<std::string>& args = {}) {
  std::vector<std::string> a{"run", scenario, "--out", dir};
  a.insert(a.end(), args.begin(), args.end());
  CliRun r = runCli(a);
  EXPECT_TRUE(r.exited) << "signal " << r.signal;
  EXPECT_EQ(r.status, 0) << r.err;
  return r;
}

// A fresh output folder in the scratch area; its log.
std::string outDir(const std::string& name) {
  const std::string d = scratchFile(name);
  fs::remove_all(d);
  return d;
}
std::string logIn(const std::string& dir) { return dir + "/run.flog"; }

// Per-step state hashes of an in-process run of a scenario (steps 1..N).
std::vector<std::uint64_t> inProcessHashes(const ScenarioSpec& sc) {
  Runner run(sc);
  std::vector<std::uint64_t> h;
  while (run.stepCount() < run.plannedSteps()) {
    EXPECT_EQ(run.step(), StepStatus::Ok) << run.lastError();
    h.push_back(run.world().stateHash());
  }
  return h;
}

int jointQ(const World& w, const std::string& joint) { return w.model().jointQ(w.model().jointIndex(joint)); }

// =====================================================================================
// Determinism in one process

TEST(SimLog, TwoWorldsFromOneScenarioGiveIdenticalHashesAtEveryStep) {
  for (const std::string& file : {kStand, kTilting, kScripted}) {
    SCOPED_TRACE(file);
    const ScenarioSpec sc = loadScenario(file);
    Runner a(sc), b(sc);
    std::set<std::uint64_t> distinct;
    long steps = 0;
    while (a.stepCount() < sc.steps) {
      ASSERT_EQ(a.step(), StepStatus::Ok);
      ASSERT_EQ(b.step(), StepStatus::Ok);
      ++steps;
      ASSERT_EQ(a.world().stateHash(), b.world().stateHash()) << "step " << steps;
      ASSERT_EQ(bitsOf(a.world().state().v[a.world().model().nv - 1]), bitsOf(b.world().state().v[b.world().model().nv - 1]));
      distinct.insert(a.world().stateHash());
    }
    EXPECT_EQ(steps, sc.steps);
    // The state moves (at least t does): every step has its own hash.
    EXPECT_EQ(static_cast<long>(distinct.size()), steps);
  }
}

TEST(SimLog, StandScenarioCarriesTheRobotsWeightThroughTheSole) {
  // Guards the fixture itself: the robot lands and stands (so the logs below
  // hold real contact data), and the push changes the run from its step on.
  Runner run(loadScenario(kStand));
  const double weight = run.world().model().totalMass() * 9.81;
  ASSERT_NEAR(weight, 2.8 * 9.81, 1e-9);
  while (run.stepCount() < 700) ASSERT_EQ(run.step(), StepStatus::Ok);  // t = 0.175 s, before the push
  const ForceTorqueReading& ft = run.world().sensors().ft.at(0);
  EXPECT_NEAR(ft.normal_force, weight, 0.01 * weight);
  EXPECT_NEAR(ft.wrench_sensor.lin().z(), -weight, 0.01 * weight);  // the foot pushes down on the ground
  EXPECT_TRUE(ft.valid_zmp);
  EXPECT_LT(std::abs(ft.zmp_sole.x()), 1e-3);
}

TEST(SimLog, HashesAgreeUntilTheFirstStepThatSeesADifferentInput) {
  // Same scenario but a stronger push (from t = 0.2 s = step 800): hashes equal
  // up to state step 800, different from state step 801 on.
  const std::string text = readWhole(kStand);
  const std::string dir = fs::path(kStand).parent_path().string();
  const ScenarioSpec a = parseScenarioText(text, "a.yaml", dir);
  const ScenarioSpec b = parseScenarioText(edited(text, "force: [0.5, 0, 0]", "force: [0.6, 0, 0]"), "b.yaml", dir);
  const std::vector<std::uint64_t> ha = inProcessHashes(a), hb = inProcessHashes(b);
  ASSERT_EQ(ha.size(), 2000u);
  ASSERT_EQ(hb.size(), 2000u);
  for (std::size_t i = 0; i < 800; ++i) ASSERT_EQ(ha[i], hb[i]) << "state step " << i + 1;
  for (std::size_t i = 800; i < 2000; ++i) ASSERT_NE(ha[i], hb[i]) << "state step " << i + 1;
}

// =====================================================================================
// Determinism across processes

TEST(SimLog, TwoProcessesWriteByteIdenticalLogs) {
  const std::string da = outDir("a"), db = outDir("b");
  const std::string a = logIn(da), b = logIn(db);
  const CliRun ra = runOk(kStand, da);
  const CliRun rb = runOk(kStand, db);
  const std::string ba = readWhole(a), bb = readWhole(b);
  ASSERT_GT(ba.size(), 2000u * 8u);
  EXPECT_TRUE(ba == bb) << "logs of two runs differ";
  EXPECT_FALSE(fs::exists(a + ".tmp"));
  // The wall time is printed, not logged.
  EXPECT_NE(ra.out.find("wall time "), std::string::npos) << ra.out;
  const LogReader log(a);
  EXPECT_FALSE(log.header().find("wall") != std::string::npos);
  EXPECT_FALSE(log.header().find(da) != std::string::npos);  // nor the output path
  EXPECT_EQ(log.numRecords(), 2000);
  EXPECT_TRUE(log.completed());
  // The printed final hash is the last record's hash, and both equal an
  // in-process run's hashes at every step.
  const std::vector<std::uint64_t> h = inProcessHashes(loadScenario(kStand));
  const int hf = log.layout().index("hash");
  ASSERT_GE(hf, 0);
  for (long i = 0; i < log.numRecords(); ++i) ASSERT_EQ(log.bits(i, hf), h[static_cast<std::size_t>(i)]) << "record " << i;
  EXPECT_NE(ra.out.find("state hash " + hexOf(h.back())), std::string::npos) << ra.out;
  EXPECT_NE(rb.out.find("state hash " + hexOf(h.back())), std::string::npos) << rb.out;
  EXPECT_NE(ra.out.find("steps 2000 (1 to 2000), t = 0.5 s"), std::string::npos) << ra.out;
  std::uint64_t chain = 1469598103934665603ULL;  // FNV-1a of the per-step hashes' bytes
  for (std::uint64_t x : h)
    for (int k = 0; k < 8; ++k) chain = (chain ^ ((x >> (8 * k)) & 0xff)) * 1099511628211ULL;
  EXPECT_EQ(log.runHash(), chain);
  EXPECT_NE(ra.out.find("run hash " + hexOf(chain)), std::string::npos) << ra.out;
}

// =====================================================================================
// Log contents and CSV export

TEST(SimLog, CsvExportHoldsTheSimulatedValues) {
  const std::string dir = outDir("csv"), log = logIn(dir), csv = scratchFile("out.csv");
  runOk(kStand, dir, {"--quiet"});
  const CliRun r = runCli({"log-csv", log, "--signals", "t,q.knee,ft.sole.fz,zmp.sole.x,contact.sole.points,cmd.knee,ext.upper.fx",
                           "--output", csv});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_FALSE(fs::exists(csv + ".tmp"));
  const std::vector<std::string> rows = lines(readWhole(csv));
  ASSERT_EQ(rows.size(), 2001u);
  EXPECT_EQ(rows[0], "t,q.knee,ft.sole.fz,zmp.sole.x,contact.sole.points,cmd.knee,ext.upper.fx");

  // The same run in this process: every CSV value reads back as the very same double.
  Runner run(loadScenario(kStand));
  const World& w = run.world();
  const int knee = jointQ(w, "knee");
  int pushed = 0, commanded = 0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    ASSERT_EQ(run.step(), StepStatus::Ok);
    const std::vector<std::string> c = split(rows[i], ',');
    ASSERT_EQ(c.size(), 7u) << rows[i];
    ASSERT_EQ(bitsOf(std::strtod(c[0].c_str(), nullptr)), bitsOf(w.state().t)) << rows[i];
    ASSERT_EQ(bitsOf(std::strtod(c[1].c_str(), nullptr)), bitsOf(w.state().q[knee])) << rows[i];
    const ForceTorqueReading& ft = w.sensors().ft[0];
    ASSERT_EQ(bitsOf(std::strtod(c[2].c_str(), nullptr)), bitsOf(ft.wrench_sensor.lin().z())) << rows[i];
    ASSERT_EQ(bitsOf(std::strtod(c[3].c_str(), nullptr)), bitsOf(ft.zmp_sole.x())) << rows[i];
    int touching = 0;
    for (const ContactPointState& p : w.state().contact) touching += p.status != PointContact::Lifted;
    ASSERT_EQ(std::stoi(c[4]), touching) << rows[i];
    ASSERT_EQ(bitsOf(std::strtod(c[5].c_str(), nullptr)), bitsOf(w.state().commands.value[1])) << rows[i];
    ASSERT_EQ(bitsOf(std::strtod(c[6].c_str(), nullptr)), bitsOf(run.lastExternal().at(0).lin().x())) << rows[i];
    pushed += std::strtod(c[6].c_str(), nullptr) == 0.5;
    commanded += std::strtod(c[5].c_str(), nullptr) == 0.05;
  }
  // The scripted inputs landed where the scenario puts them: the push on the
  // 200 steps of [0.2, 0.25) s, the knee set-point from the control update at 0.3 s.
  EXPECT_EQ(pushed, 200);
  EXPECT_EQ(commanded, 2000 - 1200);
  EXPECT_EQ(split(rows[800], ',')[6], "0");    // state step 800: during step 799
  EXPECT_EQ(split(rows[801], ',')[6], "0.5");  // state step 801: during step 800 (t = 0.2 s)
}

TEST(SimLog, CsvSignalSelection) {
  const std::string dir = outDir("sel"), log = logIn(dir);
  runOk(kStand, dir, {"--quiet"});
  // A prefix pattern, every K-th record, standard output.
  const CliRun r = runCli({"log-csv", log, "--signals", "step,q.*", "--every", "100"});
  ASSERT_EQ(r.status, 0) << r.err;
  const std::vector<std::string> rows = lines(r.out);
  ASSERT_EQ(rows.size(), 21u);
  EXPECT_EQ(rows[0], "step,q.base.x,q.base.y,q.base.z,q.base.qw,q.base.qx,q.base.qy,q.base.qz,q.ankle,q.knee");
  EXPECT_EQ(split(rows[1], ',')[0], "1");
  EXPECT_EQ(split(rows[2], ',')[0], "101");
  EXPECT_EQ(split(rows[20], ',')[0], "1901");
  // --list names every field once, with its type.
  const CliRun l = runCli({"log-csv", log, "--list"});
  ASSERT_EQ(l.status, 0) << l.err;
  const std::vector<std::string> names = lines(l.out);
  EXPECT_EQ(names.front(), "step i64");
  EXPECT_EQ(names.back(), "hash u64");
  EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), names.size());
  for (const char* n : {"t f64", "v.knee f64", "enc.q.ankle f64", "imu.qw f64", "ft.sole.tx f64", "zmp.sole.valid u64",
                        "cmd_rate.knee f64", "tau.ankle f64", "ext.upper.tz f64"})
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
  // An unknown signal is named.
  expectOneLineError(runCli({"log-csv", log, "--signals", "t,q.hip"}), 1, {log, "no signal 'q.hip'"});
  expectOneLineError(runCli({"log-csv", log, "--signals", "t,,q.knee"}), 2, {"empty signal name"});
}

// =====================================================================================
// Replay

TEST(SimLog, ReplayOfAnUntouchedLogIsIdentical) {
  for (const std::string& file : {kStand, kTilting, kScripted}) {
    SCOPED_TRACE(file);
    const std::string dir = outDir("replay"), log = logIn(dir);
    runOk(file, dir, {"--quiet"});
    const long n = LogReader(log).numRecords();
    const CliRun r = runCli({"replay", log});
    EXPECT_EQ(r.status, 0) << r.out << r.err;
    EXPECT_EQ(r.err, "");
    EXPECT_EQ(r.out.rfind("identical: " + std::to_string(n) + " steps (1 to " + std::to_string(n) + ")", 0), 0u) << r.out;
  }
}

struct Flip {
  std::string field;  // signal name
  long record;        // 0-based
  int bit;
  std::string label;  // how replay names it
};

TEST(SimLog, ReplayReportsAOneBitChangeWithItsStepAndQuantity) {
  const std::string dir = outDir("orig"), log = logIn(dir);
  runOk(kStand, dir, {"--quiet"});
  const std::string original = readWhole(log);
  const LogReader reader(log);
  const double dt = 0.00025;
  for (const Flip& f : {Flip{"q.knee", 1000, 0, "q[joint 'knee']"}, Flip{"v.base.wy", 5, 51, "v[base angular velocity y]"},
                        Flip{"ft.sole.fz", 1500, 12, "ft.sole.fz"}, Flip{"cmd.knee", 1700, 40, "cmd.knee"},
                        Flip{"q.base.z", 0, 63, "q[base position z]"}}) {
    SCOPED_TRACE(f.field);
    const int field = reader.layout().index(f.field);
    ASSERT_GE(field, 0);
    const std::size_t off = reader.recordOffset(f.record) + 8 * static_cast<std::size_t>(field);
    std::string bytes = original;
    bytes[off + f.bit / 8] = static_cast<char>(bytes[off + f.bit / 8] ^ (1 << (f.bit % 8)));
    const std::string bad = scratchFile("flipped.flog");
    writeBytes(bad, bytes);
    std::uint64_t was, now;
    std::memcpy(&was, original.data() + off, 8);
    std::memcpy(&now, bytes.data() + off, 8);
    ASSERT_EQ(was ^ now, std::uint64_t{1} << f.bit);
    const CliRun r = runCli({"replay", bad});
    ASSERT_TRUE(r.exited);
    EXPECT_EQ(r.status, 1) << r.out << r.err;
    const long step = f.record + 1;
    const std::string expect = "differs at step " + std::to_string(step) + " (t = " +
                               shortestText(static_cast<double>(step) * dt) + " s): " + f.label + " " + hexOf(now) +
                               " != " + hexOf(was);
    EXPECT_EQ(r.out.rfind(expect, 0), 0u) << "expected: " << expect << "\ngot: " << r.out;
    EXPECT_EQ(lines(r.out).size(), 1u) << r.out;
  }
}

// The driver behind `fulcrum replay` and `fulcrum view`, as an embedder calls it:
// every record matched, the callback sees each record in order and can stop the
// replay, and a one-bit change is a Differs result naming the step and field.
TEST(SimLog, ReplayLogDriverMatchesStopsAndReportsTheFirstDifference) {
  const std::string dir = outDir("driver"), log = logIn(dir);
  runOk(kStand, dir, {"--quiet"});
  const LogReader reader(log);
  ASSERT_GT(reader.numRecords(), 1000);
  {
    auto run = fulcrum::scenario::makeReplayRunner(reader.header(), log);
    long expected = 0;
    bool in_order = true;
    const fulcrum::scenario::ReplayResult r = fulcrum::scenario::replayLog(*run, reader, [&](long i) {
      in_order = in_order && i == expected && run->world().state().step == reader.firstStep() + i;
      ++expected;
      return true;
    });
    EXPECT_EQ(r.outcome, fulcrum::scenario::ReplayResult::Outcome::Identical);
    EXPECT_EQ(r.steps, reader.numRecords());
    EXPECT_EQ(expected, reader.numRecords());
    EXPECT_TRUE(in_order);
    EXPECT_EQ(run->stateHash(), reader.bits(reader.numRecords() - 1, reader.layout().index("hash")));
  }
  {
    auto run = fulcrum::scenario::makeReplayRunner(reader.header(), log);
    const fulcrum::scenario::ReplayResult r =
        fulcrum::scenario::replayLog(*run, reader, [&](long i) { return i < 99; });
    EXPECT_EQ(r.outcome, fulcrum::scenario::ReplayResult::Outcome::Stopped);
    EXPECT_EQ(r.steps, 100);
    EXPECT_EQ(run->world().state().step, reader.firstStep() + 99);
  }
  std::string bytes = readWhole(log);
  const int field = reader.layout().index("q.knee");
  ASSERT_GE(field, 0);
  const std::size_t off = reader.recordOffset(700) + 8 * static_cast<std::size_t>(field);
  bytes[off] = static_cast<char>(bytes[off] ^ 1);
  const std::string bad = scratchFile("driver_flipped.flog");
  writeBytes(bad, bytes);
  const LogReader flipped(bad);
  auto run = fulcrum::scenario::makeReplayRunner(flipped.header(), bad);
  long calls = 0;
  const fulcrum::scenario::ReplayResult r = fulcrum::scenario::replayLog(*run, flipped, [&](long) { return ++calls, true; });
  EXPECT_EQ(r.outcome, fulcrum::scenario::ReplayResult::Outcome::Differs);
  EXPECT_EQ(r.step, flipped.firstStep() + 700);
  EXPECT_EQ(r.steps, 700);
  EXPECT_EQ(calls, 700);
  EXPECT_EQ(r.what.rfind("q[joint 'knee'] ", 0), 0u) << r.what;
}

// =====================================================================================
// Checkpoints

TEST(SimLog, CheckpointRestoreIntoAFreshWorldIsBitIdentical) {
  struct Case {
    std::string file;
    long k;
    bool records_too;  // K on a control step: the held sensor readings match too
  };
  for (const Case& c : {Case{kStand, 900, true}, Case{kStand, 901, false}, Case{kTilting, 600, true},
                        Case{kScripted, 0, true}, Case{kScripted, 137, true}}) {
    SCOPED_TRACE(c.file + " K = " + std::to_string(c.k));
    const ScenarioSpec sc = loadScenario(c.file);
    // Uninterrupted.
    Runner a(sc);
    const LogLayout layout = LogLayout::forWorld(a.world(), a.externalBodies(), a.externalNames());
    std::vector<std::vector<unsigned char>> full;
    std::vector<std::uint64_t> ha;
    while (a.stepCount() < sc.steps) {
      ASSERT_EQ(a.step(), StepStatus::Ok);
      ha.push_back(a.world().stateHash());
      full.emplace_back(layout.recordBytes());
      layout.fill(a.world(), a.lastExternal(), full.back().data());
    }
    // K steps, checkpoint to a file, restore into a fresh world, N - K steps.
    const std::string file = scratchFile("state.ckpt");
    {
      Runner b(sc);
      while (b.stepCount() < c.k) ASSERT_EQ(b.step(), StepStatus::Ok);
      const Checkpoint ck = b.checkpoint();
      EXPECT_EQ(ck.scenario_hash, fulcrum::scenario::scenarioHash(sc));
      EXPECT_EQ(ck.state_hash, b.world().stateHash());
      writeCheckpoint(file, ck);
    }
    EXPECT_FALSE(fs::exists(file + ".tmp"));
    const Checkpoint ck = readCheckpoint(file);
    EXPECT_EQ(ck.state.step, c.k);
    Runner fresh(sc);
    fresh.restore(ck, file);
    EXPECT_EQ(fresh.world().stateHash(), ck.state_hash);
    if (c.k > 0) {
      EXPECT_EQ(ck.state_hash, ha[static_cast<std::size_t>(c.k - 1)]);
    }
    std::vector<unsigned char> rec(layout.recordBytes());
    while (fresh.stepCount() < sc.steps) {
      ASSERT_EQ(fresh.step(), StepStatus::Ok);
      const std::size_t i = static_cast<std::size_t>(fresh.world().state().step - 1);
      ASSERT_EQ(fresh.world().stateHash(), ha[i]) << "state step " << i + 1;
      if (c.records_too) {
        layout.fill(fresh.world(), fresh.lastExternal(), rec.data());
        ASSERT_TRUE(rec == full[i]) << "record of state step " << i + 1;
      }
    }
  }
}

// A checkpoint between two controller updates (901 is not a multiple of
// control_every = 4) carries the held sensor readings: the resumed records equal
// the uninterrupted ones field for field.
TEST(SimLog, ResumeBetweenControllerUpdatesKeepsTheHeldSensors) {
  const std::string df = outDir("full"), d2 = outDir("second");
  const std::string full = logIn(df), second = logIn(d2);
  const std::string ck = scratchFile("k901.ckpt");
  runOk(kStand, df, {"--quiet"});
  runOk(kStand, outDir("first"), {"--quiet", "--checkpoint-at", "901", "--checkpoint", ck});
  runOk(kStand, d2, {"--quiet", "--resume", ck});
  const LogReader lf(full), l2(second);
  ASSERT_EQ(l2.numRecords(), 1099);
  const std::size_t R = lf.layout().recordBytes();
  for (long i = 0; i < 1099; ++i)
    ASSERT_EQ(std::memcmp(l2.record(i), lf.record(901 + i), R), 0) << "step " << 902 + i;
}

TEST(SimLog, ResumeInAFreshProcessContinuesTheRunBitForBit) {
  const std::string df = outDir("full"), d1 = outDir("first"), d2 = outDir("second");
  const std::string full = logIn(df), first = logIn(d1), second = logIn(d2);
  const std::string ck = scratchFile("k900.ckpt");
  runOk(kStand, df, {"--quiet"});
  const CliRun rc = runOk(kStand, d1, {"--checkpoint-at", "900", "--checkpoint", ck});
  EXPECT_NE(rc.out.find("checkpoint " + ck + " at step 900"), std::string::npos) << rc.out;
  ASSERT_TRUE(fs::exists(ck));
  const CliRun rr = runOk(kStand, d2, {"--resume", ck});
  EXPECT_NE(rr.out.find("steps 1100 (901 to 2000)"), std::string::npos) << rr.out;

  const LogReader lf(full), l1(first), l2(second);
  ASSERT_EQ(lf.numRecords(), 2000);
  ASSERT_EQ(l1.numRecords(), 2000);
  ASSERT_EQ(l2.numRecords(), 1100);
  EXPECT_EQ(l2.firstStep(), 901);
  const int hf = lf.layout().index("hash");
  for (long i = 0; i < 900; ++i) ASSERT_EQ(l1.bits(i, hf), lf.bits(i, hf)) << "record " << i;
  // Steps 901..2000 of the resumed process: the same hashes and the same records.
  const std::size_t R = lf.layout().recordBytes();
  for (long i = 0; i < 1100; ++i) {
    ASSERT_EQ(l2.bits(i, hf), lf.bits(900 + i, hf)) << "step " << 901 + i;
    ASSERT_EQ(std::memcmp(l2.record(i), lf.record(900 + i), R), 0) << "step " << 901 + i;
  }
  EXPECT_EQ(readCheckpoint(ck).state_hash, lf.bits(899, hf));
  // The resumed log replays from its embedded checkpoint.
  const CliRun r = runCli({"replay", second});
  EXPECT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_EQ(r.out.rfind("identical: 1100 steps (901 to 2000)", 0), 0u) << r.out;
}

TEST(SimLog, CheckpointFilesAreValidated) {
  const std::string ck = scratchFile("v.ckpt");
  runOk(kStand, outDir("v"), {"--quiet", "--checkpoint-at", "40", "--checkpoint", ck});
  const std::string bytes = readWhole(ck);
  const Checkpoint c = decodeCheckpoint(bytes, "x");
  EXPECT_EQ(c.state.step, 40);
  EXPECT_EQ(c.state.contact.size(), 6u);
  EXPECT_EQ(encodeCheckpoint(c), bytes);
  auto decodeError = [](const std::string& b) {
    try {
      decodeCheckpoint(b, "ck");
    } catch (const LogError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(decodeError(bytes.substr(0, bytes.size() - 9)).rfind("ck: truncated checkpoint", 0), 0u);
  std::string flipped = bytes;
  flipped[70] = static_cast<char>(flipped[70] ^ 4);  // inside q[0]
  EXPECT_EQ(decodeError(flipped), "ck: corrupt checkpoint: checksum mismatch");
  EXPECT_EQ(decodeError("hello world, not a checkpoint"), "ck: not a Fulcrum checkpoint");

  // Through the CLI: a corrupt file, another scenario's checkpoint, a bad K.
  const std::string bad = writeScratch("bad.ckpt", flipped);
  const std::string o = outDir("never");
  expectOneLineError(runCli({"run", kStand, "--out", o, "--resume", bad}), 1, {bad, "checksum mismatch"});
  expectOneLineError(runCli({"run", kTilting, "--out", o, "--resume", ck}), 1, {ck, "another scenario"});
  expectOneLineError(runCli({"run", kStand, "--out", o, "--checkpoint-at", "5"}), 2, {"--checkpoint FILE"});
  expectOneLineError(runCli({"run", kStand, "--out", o, "--checkpoint-at", "2001", "--checkpoint", ck}), 2,
                     {"2001", "0 to 2000"});
  expectOneLineError(runCli({"run", kStand, "--out", o, "--resume", scratchFile("none.ckpt")}), 1,
                     {"none.ckpt", "no such file"});
  // The same scenario with another duration is the same scenario text: resumable.
  expectOneLineError(runCli({"run", kStand, "--out", o, "--resume", ck, "--duration", "0.005"}), 1,
                     {ck, "checkpoint at step 40, beyond the scenario's 20 steps"});
  EXPECT_FALSE(fs::exists(o + "/run.flog"));
}

// =====================================================================================
// Divergence guard

TEST(SimLog, DivergenceStopsWithACompleteLogUpToTheLastGoodStep) {
  const std::string dir = outDir("diverged"), log = logIn(dir);
  const CliRun r = runCli({"run", kDiverge, "--out", dir, "--quiet"});
  expectOneLineError(r, 1, {"diverge.yaml: ", "simulation diverged", dir});
  const std::regex re(R"(simulation diverged at step (\d+), t = ([0-9.e+-]+) s: ([qv]) of (.+) = (\S+))");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.err, m, re)) << r.err;
  const long step = std::stol(m[1]);
  const double t = std::stod(m[2]);
  EXPECT_GT(step, 1);
  EXPECT_NEAR(t, static_cast<double>(step) * 0.01, 1e-12);
  EXPECT_TRUE(!std::isfinite(std::stod(m[5])) || std::abs(std::stod(m[5])) > 1000.0) << r.err;

  ASSERT_TRUE(fs::exists(log));
  EXPECT_FALSE(fs::exists(log + ".tmp"));
  const LogReader reader(log);
  EXPECT_FALSE(reader.completed());
  EXPECT_EQ(reader.numRecords(), step - 1);
  EXPECT_NE(r.err.find(reader.error()), std::string::npos) << reader.error();
  EXPECT_EQ(reader.error().rfind("simulation diverged at step " + std::to_string(step) + ",", 0), 0u);
  // The last good state is in the log and within the guard's limits.
  const long last = reader.numRecords() - 1;
  EXPECT_EQ(reader.i64(last, 0), step - 1);
  for (const LogField& f : reader.layout().fields()) {
    if (f.type != FieldType::F64) continue;
    const int i = reader.layout().index(f.name);
    EXPECT_TRUE(std::isfinite(reader.f64(last, i))) << f.name;
    if (f.name.rfind("v.", 0) == 0) {
      EXPECT_LE(std::abs(reader.f64(last, i)), 1000.0) << f.name;
    }
  }
  // Readable by the other commands too; replay reproduces the divergence.
  const CliRun csv = runCli({"log-csv", log, "--signals", "step,q.base.z"});
  EXPECT_EQ(csv.status, 0) << csv.err;
  EXPECT_EQ(lines(csv.out).size(), static_cast<std::size_t>(step));
  EXPECT_NE(csv.err.find("stopped early"), std::string::npos) << csv.err;
  const CliRun rep = runCli({"replay", log});
  EXPECT_EQ(rep.status, 0) << rep.out << rep.err;
  EXPECT_EQ(rep.out.rfind("identical: " + std::to_string(step - 1) + " steps, then the recorded divergence: " +
                              reader.error(), 0), 0u) << rep.out;
  // The summary says so too, and the other outputs cover the steps before.
  std::ifstream sin(dir + "/summary.json");
  const ojson summary = ojson::parse(sin);
  EXPECT_EQ(summary["fell_reason"], "diverged");
  EXPECT_EQ(summary["error"], reader.error());
  EXPECT_EQ(summary["steps"].get<long>(), step - 1);
}

// =====================================================================================
// Atomic writes

TEST(SimLog, AKilledRunLeavesNoFileUnderTheFinalName) {
  const std::string scenario = scenarioCopy(kStand, "duration: 0.5", "duration: 2000.0");  // 8e6 steps
  const std::string dir = outDir("killed"), log = logIn(dir);
  const std::string cmd = "timeout -s KILL 1 " + shellQuote(FULCRUM_CLI) + " run " + shellQuote(scenario) +
                          " --out " + shellQuote(dir) + " --quiet >/dev/null 2>&1";
  const int st = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_EQ(WEXITSTATUS(st), 128 + 9) << "the run was expected to be killed";
  EXPECT_FALSE(fs::exists(log));
  ASSERT_TRUE(fs::exists(log + ".tmp"));  // the partial file is only under the .tmp name
  fs::remove(log + ".tmp");
}

TEST(SimLog, AnUnwritableLogPathIsAOneLineError) {
  // The output folder under a regular file cannot be created.
  const std::string file = writeScratch("plain_file", "x");
  const std::string dir = file + "/out";
  expectOneLineError(runCli({"run", kStand, "--out", dir}), 1, {dir, "cannot create the output folder"});
}

// =====================================================================================
// Bad logs

TEST(SimLog, TruncatedAndForeignFilesAreClearErrors) {
  const std::string dir = outDir("good"), log = logIn(dir);
  runOk(kStand, dir, {"--quiet"});
  const std::string bytes = readWhole(log);
  const LogReader reader(log);
  const std::size_t R = reader.layout().recordBytes();

  struct Case {
    std::string name, bytes, message;
  };
  std::string version = bytes;
  version[8] = 99;
  // Trailer of a complete run: magic, count, run hash, status, error length, length, end magic.
  std::string trailer = bytes;
  trailer[bytes.size() - 32] = static_cast<char>(trailer[bytes.size() - 32] ^ 1);  // in the whole-run hash
  std::string count = bytes;
  count[bytes.size() - 40] = static_cast<char>(count[bytes.size() - 40] ^ 1);  // in the record count
  std::string step_hash = bytes;  // a per-step hash no longer chains to the run hash
  const std::size_t hash_at = reader.recordOffset(99) + 8 * static_cast<std::size_t>(reader.layout().index("hash"));
  step_hash[hash_at] = static_cast<char>(step_hash[hash_at] ^ 1);
  std::string step_field = bytes;  // a record out of sequence
  step_field[reader.recordOffset(10)] = static_cast<char>(step_field[reader.recordOffset(10)] ^ 2);
  std::string header = bytes;
  header[41] = '#';  // inside the JSON text
  const std::vector<Case> cases = {
      {"mid_record.flog", bytes.substr(0, reader.recordOffset(1234) + R / 2), "truncated at record 1234 of 2000"},
      {"record_edge.flog", bytes.substr(0, reader.recordOffset(7)), "truncated at record 7 of 2000"},
      {"no_records.flog", bytes.substr(0, reader.recordOffset(0)), "truncated at record 0 of 2000"},
      {"in_trailer.flog", bytes.substr(0, bytes.size() - 10), "truncated in the trailer (after record 2000)"},
      {"in_header.flog", bytes.substr(0, 100), "truncated in the header"},
      {"in_prefix.flog", bytes.substr(0, 20), "truncated in the prefix"},
      {"version.flog", version, "log format version 99, this build reads version 1"},
      {"run_hash.flog", trailer, "corrupt: the whole-run hash"},
      {"step_hash.flog", step_hash, "corrupt: the whole-run hash"},
      {"count.flog", count, "corrupt trailer: it counts 2001 records, the file holds 2000"},
      {"step_field.flog", step_field, "corrupt record 10: step 9, expected 11"},
      {"header.flog", header, "corrupt header"},
      {"text.flog", "hello, this is not a log at all\n", "not a Fulcrum log"},
      {"empty.flog", "", "empty file, not a Fulcrum log"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string path = writeScratch(c.name, c.bytes);
    expectOneLineError(runCli({"replay", path}), 1, {path + ": " + c.message});
    expectOneLineError(runCli({"log-csv", path}), 1, {path + ": " + c.message});
  }
  // A URDF is not a log; nor is a folder or a missing file.
  expectOneLineError(runCli({"replay", kBundled}), 1, {kBundled + ": not a Fulcrum log"});
  expectOneLineError(runCli({"replay", scratchDir().string()}), 1, {"it is a directory"});
  expectOneLineError(runCli({"replay", scratchFile("missing.flog")}), 1, {"missing.flog: cannot open log: no such file"});
}

// Header step counts are range-checked before any arithmetic on them (a float,
// INT64_MAX, a negative start, a start after the plan), and a layout made for
// another world refuses to fill a record instead of writing past it.
TEST(SimLog, HeaderStepCountsAreRangeChecked) {
  const std::string dir = outDir("steps"), log = logIn(dir);
  runOk(kStand, dir, {"--quiet"});
  const std::string bytes = readWhole(log);
  const std::string good = R"("planned_steps":2000,"start_step":0)";
  ASSERT_NE(bytes.find(good), std::string::npos);
  auto edit = [&](const std::string& to) {
    std::string b = bytes;
    b.replace(b.find(good), good.size(), to);
    std::uint64_t len;
    std::memcpy(&len, b.data() + 16, 8);
    len = len + to.size() - good.size();
    std::memcpy(b.data() + 16, &len, 8);
    return b;
  };
  struct Case {
    std::string name, header, message;
  };
  const std::vector<Case> cases = {
      {"int64_max.flog", R"("planned_steps":9223372036854775807,"start_step":-1)",
       "corrupt header: planned_steps = 9223372036854775807 is outside [0, 1000000000]"},
      {"negative_start.flog", R"("planned_steps":2000,"start_step":-1)",
       "corrupt header: start_step = -1 is outside [0, 1000000000]"},
      {"float.flog", R"("planned_steps":1.5e300,"start_step":0)", "corrupt header: planned_steps is not an integer (1.5e+300)"},
      {"string.flog", R"("planned_steps":"2000","start_step":0)", "corrupt header: planned_steps is not an integer (\"2000\")"},
      {"after_plan.flog", R"("planned_steps":2000,"start_step":2001)",
       "corrupt header: start_step 2001 is after planned_steps 2000"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string path = writeScratch(c.name, edit(c.header));
    expectOneLineError(runCli({"replay", path}), 1, {path + ": " + c.message});
    expectOneLineError(runCli({"log-csv", path}), 1, {path + ": " + c.message});
  }
  // The unedited bytes still read.
  EXPECT_EQ(LogReader(writeScratch("steps_good.flog", edit(good))).numRecords(), 2000);
}

TEST(SimLog, ALayoutOfAnotherWorldDoesNotWritePastTheRecord) {
  // The pendulum's layout and the 26-DOF humanoid's world: a much larger record.
  Runner pendulum(loadScenario(kStand));
  Runner humanoid(loadScenario(std::string(FULCRUM_SOURCE_DIR) + "/scenarios/humanoid_kick.yaml"));
  const LogLayout small = LogLayout::forWorld(pendulum.world(), pendulum.externalBodies(), pendulum.externalNames());
  const LogLayout big = LogLayout::forWorld(humanoid.world(), humanoid.externalBodies(), humanoid.externalNames());
  ASSERT_LT(small.recordBytes(), big.recordBytes());
  std::vector<unsigned char> buf(small.recordBytes() + 64, 0xAB);
  EXPECT_THROW(small.fill(humanoid.world(), humanoid.lastExternal(), buf.data()), std::logic_error);
  for (std::size_t i = 0; i < buf.size(); ++i) ASSERT_EQ(buf[i], 0xAB) << "byte " << i << " written";
  // Its own world fills exactly its record.
  small.fill(pendulum.world(), pendulum.lastExternal(), buf.data());
  for (std::size_t i = small.recordBytes(); i < buf.size(); ++i) ASSERT_EQ(buf[i], 0xAB) << "byte " << i << " written";
}

// =====================================================================================
// Model hash

TEST(SimLog, ModelHashCoversTheFileBytesAndTheModelsNumbers) {
  const std::string xml = readWhole(kBundled);
  const Model m1 = robots::loadUrdfString(xml, "a", {true}).model;
  const Model m2 = robots::loadUrdfString(xml, "b", {true}).model;
  EXPECT_EQ(modelHash(m1), modelHash(m2));
  EXPECT_EQ(modelFileHash(xml, m1), modelFileHash(xml, m2));
  // A comment changes the file hash, not the numbers' hash.
  const std::string commented = xml + "<!-- edited -->\n";
  EXPECT_EQ(modelHash(robots::loadUrdfString(commented, "c", {true}).model), modelHash(m1));
  EXPECT_NE(modelFileHash(commented, m1), modelFileHash(xml, m1));
  // One ulp of one inertia, an axis sign, a limit, the base kind: each changes it.
  Model m = m1;
  Inertia I = m.inertia[1];
  I.Ic(1, 1) = std::nextafter(I.Ic(1, 1), 1.0);
  m.setBodyInertia(1, I);
  EXPECT_NE(modelHash(m), modelHash(m1));
  m = m1;
  m.setJointAxis(2, -m.axis[2]);
  EXPECT_NE(modelHash(m), modelHash(m1));
  m = m1;
  m.limits[0].effort = 21.0;
  EXPECT_NE(modelHash(m), modelHash(m1));
  EXPECT_NE(modelHash(robots::loadUrdfString(xml, "d", {false}).model), modelHash(m1));
}

TEST(SimLog, ReplayWithAnEditedUrdfNamesBothHashes) {
  const std::string dir = scratchFile("edited_model");
  fs::create_directories(dir);
  const std::string urdf = dir + "/robot.urdf";
  const std::string xml = readWhole(kBundled);
  writeBytes(urdf, xml);
  const std::string scenario = scenarioCopy(kStand, "duration: 0.5", "duration: 0.05", urdf);
  const std::string out = outDir("model"), log = logIn(out);
  runOk(scenario, out, {"--quiet"});
  const std::uint64_t logged = LogReader(log).modelHash();
  ASSERT_EQ(logged, modelFileHash(xml, robots::loadUrdfString(xml, urdf, {true}).model));
  EXPECT_EQ(runCli({"replay", log}).status, 0);

  // Heavier upper link.
  const std::string heavier = std::regex_replace(xml, std::regex(R"(<mass value="2.0"/>)"), R"(<mass value="2.1"/>)");
  ASSERT_NE(heavier, xml);
  writeBytes(urdf, heavier);
  const std::uint64_t now = modelFileHash(heavier, robots::loadUrdfString(heavier, urdf, {true}).model);
  expectOneLineError(runCli({"replay", log}), 1,
                     {log, "model hash mismatch", hexOf(logged), hexOf(now), urdf, "numbers changed"});
  // Only a comment added.
  const std::string commented = xml + "<!-- edited after logging -->\n";
  writeBytes(urdf, commented);
  const std::uint64_t now2 = modelFileHash(commented, robots::loadUrdfString(commented, urdf, {true}).model);
  expectOneLineError(runCli({"replay", log}), 1, {log, "model hash mismatch", hexOf(logged), hexOf(now2), "URDF text changed"});
  // Gone.
  fs::remove(urdf);
  expectOneLineError(runCli({"replay", log}), 1, {log, urdf, "no such file"});
}

// =====================================================================================
// Bad scenarios

struct BadScenario {
  std::string file;  // tests/data/sim/
  std::vector<std::string> culprits;
};

std::ostream& operator<<(std::ostream& o, const BadScenario& c) { return o << c.file; }

class SimLogBadScenario : public ::testing::TestWithParam<BadScenario> {};

TEST_P(SimLogBadScenario, IsAOneLineErrorNamingTheFileAndTheKey) {
  const BadScenario& c = GetParam();
  const std::string path = testData("sim/" + c.file);
  const std::string dir = outDir("never");
  const CliRun r = runCli({"run", path, "--out", dir});
  std::vector<std::string> culprits = c.culprits;
  culprits.push_back(c.file + ": ");
  expectOneLineError(r, 1, culprits);
  EXPECT_EQ(r.out, "");
  EXPECT_FALSE(fs::exists(dir + "/run.flog"));
  // The library says the same.
  try {
    Runner run(loadScenario(path));
    ADD_FAILURE() << "no error for " << c.file;
  } catch (const ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(c.file + ": ", 0), 0u) << e.what();
    for (const std::string& k : c.culprits) EXPECT_NE(std::string(e.what()).find(k), std::string::npos) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    Files, SimLogBadScenario,
    ::testing::Values(
        BadScenario{"bad_unknown_key.yaml", {"physics.durration: unknown key"}},
        BadScenario{"bad_sole_key.yaml", {"contact.soles[0].lenght: unknown key"}},
        BadScenario{"bad_contact_key.yaml", {"contact.soles[0].stifness: unknown key"}},
        BadScenario{"bad_grid.yaml", {"contact.soles[0].grid[0]", "2..64", "got 1"}},
        BadScenario{"bad_integrator.yaml", {"physics.integrator: expected 'semi_implicit_euler' or 'rk4', got 'euler'"}},
        BadScenario{"bad_dt.yaml", {"physics.dt: expected a number > 0, got -0.001"}},
        BadScenario{"bad_dt_large.yaml", {"physics.dt: expected at most 0.01 s, got 0.02"}},
        BadScenario{"bad_dt_small.yaml", {"physics.dt: expected at least 1e-06 s (1 us), got 1e-09"}},
        BadScenario{"bad_duration_type.yaml", {"physics.duration: expected a finite number, got 'long'"}},
        BadScenario{"bad_mode.yaml", {"actuators.joints.knee.mode: expected 'passive', 'torque', 'velocity' or 'position', got 'impedance'"}},
        BadScenario{"bad_actuator_joint.yaml", {"actuators.joints.hip: unknown joint 'hip'"}},
        BadScenario{"bad_initial_joint.yaml", {"initial.joints.hip: unknown joint 'hip'"}},
        BadScenario{"bad_effort_zero.yaml", {"actuator on joint 'knee'", "effort limit is 0"}},
        BadScenario{"bad_sole_frame.yaml", {"contact.soles[0].frame: unknown frame 'toe'"}},
        BadScenario{"bad_sole_fixed_base.yaml", {"contact.soles[0].frame", "welded to the world"}},
        BadScenario{"bad_ground_type.yaml", {"ground.kind: expected 'static', 'tilting' or 'scripted', got 'bumpy'"}},
        BadScenario{"bad_command_joint.yaml", {"commands[0].joint: joint 'ankle' has no actuator"}},
        BadScenario{"bad_wrench_link.yaml", {"pushes[0].link", "welded to the world"}},
        BadScenario{"bad_force_length.yaml", {"pushes[0].force: expected a list of 3 numbers"}},
        BadScenario{"bad_model_missing.yaml", {"robot.urdf: ", "no_such_robot.urdf: cannot open URDF file: no such file"}},
        BadScenario{"bad_base_fixed.yaml", {"initial.base: given, but the robot has a fixed base"}},
        BadScenario{"bad_stiffness_nan.yaml", {"contact.soles[0].stiffness: expected a finite number, got '.nan'"}},
        BadScenario{"bad_stiffness_absurd.yaml", {"contact.soles[0].stiffness: absurd value 1e+10 (magnitude above 1e9)"}},
        BadScenario{"bad_yaml.yaml", {"invalid YAML", "line 2"}},
        BadScenario{"bad_empty.yaml", {"scenario file is empty"}}),
    [](const ::testing::TestParamInfo<BadScenario>& info) {
      std::string n = info.param.file.substr(0, info.param.file.find('.'));
      for (char& ch : n)
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
      return n;
    });

TEST(SimLog, MissingScenarioAndUsageErrors) {
  expectOneLineError(runCli({"run", scratchFile("none.yaml")}), 1, {"none.yaml: cannot open scenario: no such file"});
  expectOneLineError(runCli({"run"}), 2, {"scenario"});
  expectOneLineError(runCli({"replay"}), 2, {"log"});
  expectOneLineError(runCli({"rn", kStand}), 2, {"unknown command 'rn'", "run"});
  // An unknown command that names an old one: the message says what to use.
  expectOneLineError(runCli({"simulate", kStand}), 2, {"unknown command 'simulate'", "fulcrum run"});
}

// =====================================================================================
// Logs of other scenario formats

// A log of a JSON scenario (log format 1, engine version 0.1.0 in its header:
// the scenario document under "scenario", no "scenario_format"),
// built here byte by byte: prefix, header, no records, trailer.
std::string jsonScenarioLog() {
  const std::string header =
      R"({"scenario_path":"/tmp/stand.json","scenario":{"model":"robot.urdf","dt":0.001,"duration":0.0},)"
      R"("model_name":"pendulum_foot","model_path":"/tmp/robot.urdf","model_hash":"0x0000000000000000",)"
      R"("floating":true,"dt":0.001,"control_every":4,"integrator":"semi_implicit_euler","planned_steps":0,)"
      R"("start_step":0,"start_checkpoint":"","external_bodies":[],"format":"fulcrum-log","format_version":1,)"
      R"("engine_version":"0.1.0","record_size":16,"fields":[{"name":"step","type":"i64"},{"name":"hash","type":"u64"}]})";
  std::string b = "FULCRLOG";
  auto put32 = [&b](std::uint32_t x) { for (int k = 0; k < 4; ++k) b.push_back(static_cast<char>((x >> (8 * k)) & 0xff)); };
  auto put64 = [&b](std::uint64_t x) { for (int k = 0; k < 8; ++k) b.push_back(static_cast<char>((x >> (8 * k)) & 0xff)); };
  put32(1);
  put32(0);
  put64(header.size());
  put64(16);
  put64(0);
  b += header;
  b += "FLOGTRLR";
  put64(0);                     // records
  put64(1469598103934665603ULL);  // run hash of no records
  put32(0);
  put32(0);
  put64(48);
  b += "FLOGEND\n";
  return b;
}

TEST(SimLog, ALogOfAJsonScenarioIsRefusedNamingItsFormat) {
  const std::string path = writeScratch("json_run.flog", jsonScenarioLog());
  // A valid log: log-csv still exports it.
  const LogReader reader(path);
  EXPECT_EQ(reader.numRecords(), 0);
  EXPECT_EQ(reader.headerString("engine_version"), "0.1.0");
  EXPECT_EQ(runCli({"log-csv", path}).status, 0);
  const CliRun r = runCli({"replay", path});
  expectOneLineError(r, 1, {path + ": written by a JSON scenario (log format 1, Fulcrum 0.1.0); this Fulcrum replays "
                                   "only YAML-scenario logs — re-run the scenario with 'fulcrum run'"});
  EXPECT_EQ(r.out, "");
  try {
    fulcrum::scenario::makeReplayRunner(reader.header(), path);
    ADD_FAILURE() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("written by a JSON scenario (log format 1, Fulcrum 0.1.0)"), std::string::npos);
  }
}

// A log of a YAML scenario whose header has no "scenario_schema" key still
// replays: the header is what this build writes, minus that key.
TEST(SimLog, AYamlLogWithoutTheSchemaKeyStillReplays) {
  const std::string dir = outDir("old_yaml"), log = logIn(dir);
  runOk(kStand, dir, {"--quiet"});
  std::string bytes = readWhole(log);
  const std::string key = R"("scenario_schema":2,)";
  const auto at = bytes.find(key);
  ASSERT_NE(at, std::string::npos);
  bytes.erase(at, key.size());
  // The prefix's header length shrinks by as much.
  std::uint64_t len;
  std::memcpy(&len, bytes.data() + 16, 8);
  len -= key.size();
  std::memcpy(bytes.data() + 16, &len, 8);
  const std::string old = writeScratch("old_yaml.flog", bytes);
  const CliRun r = runCli({"replay", old});
  EXPECT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_EQ(r.out.rfind("identical: 2000 steps (1 to 2000)", 0), 0u) << r.out;
}

}  // namespace
}  // namespace fulcrum::test

namespace fulcrum::test {
namespace {

// The inertia policy of `fulcrum run` (--strict-inertia, --balance-inertia,
// ...) is recorded in the log header; replay rebuilds the model under it, and
// refuses flags that ask for another.
TEST(SimLog, InertiaPolicyIsRecordedAndReplayed) {
  const std::string scenario = testData("sim/policy_triangle.yaml");
  // Default: the run loads with a warning naming the link.
  const std::string plain = outDir("policy_plain");
  CliRun r = runOk(scenario, plain, {"--quiet"});
  EXPECT_NE(r.err.find("warning: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("link 'finger'"), std::string::npos) << r.err;
  // --strict-inertia: one-line error, exit 1, no output folder.
  const std::string strict = outDir("policy_strict");
  r = runCli({"run", scenario, "--out", strict, "--strict-inertia"});
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_EQ(r.errLines().size(), 1u) << r.err;
  EXPECT_NE(r.err.find("link 'finger'"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(logIn(strict)));
  // --balance-inertia: another model (hash), recorded, replayed bit for bit.
  const std::string bal = outDir("policy_balanced");
  r = runOk(scenario, bal, {"--quiet", "--balance-inertia"});
  EXPECT_NE(r.err.find("balanced to their mean"), std::string::npos) << r.err;
  const LogReader lb(logIn(bal)), lp(logIn(plain));
  EXPECT_NE(lb.modelHash(), lp.modelHash());
  EXPECT_NE(lb.header().find("\"balance_inertia\":true"), std::string::npos) << lb.header();
  r = runCli({"replay", logIn(bal)});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out.rfind("identical: 50 steps", 0), 0u) << r.out;
  r = runCli({"replay", logIn(bal), "--balance-inertia"});
  EXPECT_EQ(r.status, 0) << r.err;
  r = runCli({"replay", logIn(plain)});
  EXPECT_EQ(r.status, 0) << r.err;
  // Asking replay for another policy is a command-line error naming both.
  r = runCli({"replay", logIn(bal), "--strict-inertia"});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("recorded with '--balance-inertia', not '--strict-inertia'"), std::string::npos) << r.err;
  r = runCli({"replay", logIn(plain), "--weld-massless"});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("the default inertia policy (no flags)"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace fulcrum::test
