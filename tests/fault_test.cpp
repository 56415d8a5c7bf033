// Faults (docs/fuzzing.md, "Faults"): `fulcrum run` killed at random moments
// leaves each output either as it was before or complete, never half-written;
// a full disk (RLIMIT_FSIZE) while writing a log, a CSV or a checkpoint is a
// clear one-line error with nothing under the final name; numerical edge
// cases are handled or refused naming the cause.
#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <iostream>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "cli_run.h"
#include <Eigen/Eigenvalues>

#include "fulcrum/io/log.h"
#include "fulcrum/scenario/scenario.h"
#include "test_util.h"

namespace fulcrum::test {
namespace {

namespace fs = std::filesystem;
using io::LogError;
using io::LogReader;

const std::string kScenario = std::string(FULCRUM_SOURCE_DIR) + "/scenarios/pendulum_moving_floor_2dof.yaml";

// `fulcrum ARGS` as a child process with stdout and stderr to files; an
// optional file-size limit (RLIMIT_FSIZE, bytes; SIGXFSZ ignored so that the
// write fails with EFBIG instead of killing the process).
struct Child {
  pid_t pid = -1;
  std::string out, err;
};

Child spawn(const std::vector<std::string>& args, long fsize_limit = -1) {
  Child c;
  c.out = scratchFile("child_out.txt");
  c.err = scratchFile("child_err.txt");
  std::vector<std::string> argv_s{FULCRUM_CLI};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  c.pid = ::fork();
  if (c.pid == 0) {
    const int in = ::open("/dev/null", O_RDONLY);
    const int o = ::open(c.out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = ::open(c.err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (in < 0 || o < 0 || e < 0) ::_exit(120);
    ::dup2(in, 0);
    ::dup2(o, 1);
    ::dup2(e, 2);
    if (fsize_limit >= 0) {
      ::signal(SIGXFSZ, SIG_IGN);
      const rlimit lim{static_cast<rlim_t>(fsize_limit), static_cast<rlim_t>(fsize_limit)};
      if (::setrlimit(RLIMIT_FSIZE, &lim) != 0) ::_exit(121);
    }
    ::execv(argv[0], argv.data());
    ::_exit(122);
  }
  return c;
}

// Waits (at most 300 s); returns the wait status.
int waitFor(const Child& c) {
  int st = 0;
  for (int i = 0; i < 30000; ++i) {
    const pid_t r = ::waitpid(c.pid, &st, WNOHANG);
    if (r == c.pid) return st;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ::kill(c.pid, SIGKILL);
  ::waitpid(c.pid, &st, 0);
  ADD_FAILURE() << "fulcrum did not finish in 300 s";
  return st;
}

std::map<std::string, std::string> filesIn(const std::string& dir) {
  std::map<std::string, std::string> m;
  if (!fs::exists(dir)) return m;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file()) m[e.path().filename().string()] = readWhole(e.path().string());
  return m;
}

// summary.json holds the wall time: compare it without that line.
std::string withoutWallTime(const std::string& s) {
  std::string out;
  std::istringstream in(s);
  for (std::string l; std::getline(in, l);)
    if (l.find("wall_time") == std::string::npos) out += l + "\n";
  return out;
}

bool sameOutput(const std::string& name, const std::string& a, const std::string& b) {
  return name == "summary.json" ? withoutWallTime(a) == withoutWallTime(b) : a == b;
}

// Killing `fulcrum run` with SIGKILL at 20 random moments of runs that
// rewrites the outputs of an earlier (shorter) run in the same folder: every
// file under a final name is the earlier run's or the new run's, complete;
// temporary files may stay behind, never under a final name.
TEST(Faults, KilledRunLeavesOldOrCompleteOutputs) {
  const std::string ref_old = scratchFile("kill_old"), ref_new = scratchFile("kill_new");
  // The earlier outputs and the complete new ones, and how long a new run takes.
  Child c = spawn({"run", kScenario, "--out", ref_old, "--quiet", "--duration", "0.5"});
  ASSERT_EQ(waitFor(c), 0) << readWhole(c.err);
  const auto t0 = std::chrono::steady_clock::now();
  c = spawn({"run", kScenario, "--out", ref_new, "--quiet", "--duration", "5"});
  ASSERT_EQ(waitFor(c), 0) << readWhole(c.err);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto old_files = filesIn(ref_old), new_files = filesIn(ref_new);
  ASSERT_GE(new_files.size(), 4u);  // run.flog, signals.csv, sticks.csv, summary.json
  ASSERT_EQ(old_files.size(), new_files.size());

  std::mt19937 rng(20261217);
  // Kill moments uniform in [0, upper]; a run that ended before its kill does
  // not count, and `upper` shrinks to how long it took (the machine's load
  // changes the wall time), until 20 kills have landed while it ran.
  double upper = 1.1 * wall;
  int killed_mid_run = 0, attempts = 0, log_old = 0, log_new = 0;
  while (killed_mid_run < 20 && attempts < 80) {
    ++attempts;
    const std::string dir = scratchFile("kill_" + std::to_string(attempts));
    fs::create_directories(dir);
    for (const auto& [name, bytes] : old_files) std::ofstream(dir + "/" + name, std::ios::binary) << bytes;
    const double delay = std::uniform_real_distribution<double>(0.0, upper)(rng);
    const auto start = std::chrono::steady_clock::now();
    c = spawn({"run", kScenario, "--out", dir, "--quiet", "--duration", "5"});
    std::this_thread::sleep_for(std::chrono::duration<double>(delay));
    int st = 0;
    const bool ended = ::waitpid(c.pid, &st, WNOHANG) == c.pid;
    if (ended) {
      upper = std::min(upper, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    } else {
      ::kill(c.pid, SIGKILL);
      st = waitFor(c);
      if (WIFSIGNALED(st)) ++killed_mid_run;
    }
    for (const auto& e : fs::directory_iterator(dir)) {
      const std::string name = e.path().filename().string();
      const auto o = old_files.find(name);
      if (o == old_files.end()) {
        // Not a final name: must be a temporary file, not an output.
        EXPECT_NE(name.find(".tmp"), std::string::npos) << "kill after " << delay << " s: stray " << name;
        continue;
      }
      const std::string bytes = readWhole(e.path().string());
      if (name == "run.flog" && !ended) ++(bytes == o->second ? log_old : log_new);
      EXPECT_TRUE(sameOutput(name, bytes, o->second) || sameOutput(name, bytes, new_files.at(name)))
          << "kill after " << delay << " s: " << name << " is neither the old nor the new output (" << bytes.size()
          << " bytes)";
    }
    // Every output is still there (old or new): a kill never removes one.
    for (const auto& [name, bytes] : old_files) EXPECT_TRUE(fs::exists(dir + "/" + name)) << name;
    // A log under its final name reads as complete.
    EXPECT_NO_THROW(LogReader(dir + "/run.flog"));
  }
  EXPECT_EQ(killed_mid_run, 20) << "in " << attempts << " attempts; the run took " << wall << " s";
  std::cout << killed_mid_run << " kills while running (" << attempts << " attempts, moments in [0, " << upper
            << "] s at the end): run.flog left old " << log_old << ", new " << log_new << "\n";
}

std::vector<std::string> lines(const std::string& s) {
  std::vector<std::string> v;
  std::istringstream in(s);
  for (std::string l; std::getline(in, l);) v.push_back(l);
  return v;
}

// A full disk while `fulcrum run` writes its log: exit 1, one line naming
// the log and the cause, and no output under its final name.
TEST(Faults, FullDiskWhileWritingTheLog) {
  const std::string dir = scratchFile("full_disk_log");
  Child c = spawn({"run", kScenario, "--out", dir, "--quiet", "--duration", "1"}, 64 * 1024);
  const int st = waitFor(c);
  ASSERT_TRUE(WIFEXITED(st)) << "killed by signal " << WTERMSIG(st) << ": " << readWhole(c.err);
  EXPECT_EQ(WEXITSTATUS(st), 1);
  const auto err = lines(readWhole(c.err));
  ASSERT_EQ(err.size(), 1u) << readWhole(c.err);
  EXPECT_EQ(err[0].rfind("fulcrum: error: ", 0), 0u) << err[0];
  EXPECT_NE(err[0].find("run.flog"), std::string::npos) << err[0];
  EXPECT_NE(err[0].find("File too large"), std::string::npos) << err[0];
  for (const char* f : {"run.flog", "signals.csv", "sticks.csv", "summary.json"})
    EXPECT_FALSE(fs::exists(dir + "/" + f)) << f;
  EXPECT_EQ(readWhole(c.out), "");
}

// The same for a checkpoint and for the CSV export, each written atomically.
TEST(Faults, FullDiskWhileWritingACheckpointOrCsv) {
  // A log to export and a checkpoint to write, with no limit.
  const std::string dir = scratchFile("full_disk_src");
  Child c = spawn({"run", kScenario, "--out", dir, "--quiet", "--duration", "0.5"});
  ASSERT_EQ(waitFor(c), 0) << readWhole(c.err);
  const std::string log = dir + "/run.flog";
  const std::string csv = scratchFile("full.csv");
  c = spawn({"log-csv", log, "--output", csv}, 4096);
  int st = waitFor(c);
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_EQ(WEXITSTATUS(st), 1);
  auto err = lines(readWhole(c.err));
  ASSERT_EQ(err.size(), 1u) << readWhole(c.err);
  EXPECT_NE(err[0].find(csv), std::string::npos) << err[0];
  EXPECT_NE(err[0].find("File too large"), std::string::npos) << err[0];
  EXPECT_FALSE(fs::exists(csv));

  // `dynamics --output` (and `bode --plot`) use the same atomic writer.
  const std::string json_out = scratchFile("full.json");
  c = spawn({"dynamics", testData("cli/pendulum.urdf"), "--input", testData("cli/good_states.json"), "--output",
             json_out},
            1000);  // the output is larger; stderr (a file too) is not
  st = waitFor(c);
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_EQ(WEXITSTATUS(st), 1);
  err = lines(readWhole(c.err));
  ASSERT_EQ(err.size(), 1u) << readWhole(c.err);
  EXPECT_NE(err[0].find(json_out + ": cannot write output file"), std::string::npos) << err[0];
  EXPECT_NE(err[0].find("File too large"), std::string::npos) << err[0];
  EXPECT_FALSE(fs::exists(json_out));

  // The checkpoint: the log fits under the limit only when it is not written,
  // so write the checkpoint through the library in a child with the limit.
  scenario::Runner run(scenario::loadScenario(kScenario));
  for (int i = 0; i < 10; ++i) ASSERT_EQ(run.step(), sim::StepStatus::Ok);
  const io::Checkpoint ck = run.checkpoint();
  const std::string ck_path = scratchFile("full.ckpt");
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::signal(SIGXFSZ, SIG_IGN);
    const rlimit lim{100, 100};
    ::setrlimit(RLIMIT_FSIZE, &lim);
    try {
      io::writeCheckpoint(ck_path, ck);
    } catch (const LogError& e) {
      const std::string what = e.what();
      ::_exit(what.find(ck_path) != std::string::npos && what.find("File too large") != std::string::npos &&
                      what.find('\n') == std::string::npos
                  ? 7
                  : 8);
    }
    ::_exit(9);
  }
  ::waitpid(pid, &st, 0);
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_EQ(WEXITSTATUS(st), 7) << "8: the message does not name the file and the cause; 9: no error";
  EXPECT_FALSE(fs::exists(ck_path));
  // Without the limit the same checkpoint is written and reads back.
  io::writeCheckpoint(ck_path, ck);
  EXPECT_EQ(io::readCheckpoint(ck_path).state_hash, ck.state_hash);
}

// ---- numerical edge cases ----------------------------------------------------

scenario::ScenarioSpec scenarioText(const std::string& text) {
  return scenario::parseScenarioText(text, "edge.yaml", std::string(FULCRUM_TEST_DATA) + "/sim");
}

std::string runToEnd(scenario::Runner& run) {
  while (run.stepCount() < run.plannedSteps()) {
    if (run.step() != sim::StepStatus::Ok) return run.lastError();
    const sim::SimState& st = run.world().state();
    if (!st.q.allFinite() || !st.v.allFinite()) return "non-finite state without a divergence";
  }
  return "";
}

// Links whose masses differ by 1e6 (1 kg, 1 g, 1 mg... down the chain): ABA
// stays finite and consistent with RNEA and CRBA to a relative 1e-9.
TEST(Faults, MassRatioOfAMillion) {
  ModelBuilder b("ratio");
  auto box = [](double m, double l) {
    return Inertia(m, Vec3(0, 0, l / 2), Vec3(m * l * l / 12, m * l * l / 12, m * 1e-4).asDiagonal());
  };
  b.addRoot("base", box(1.0, 0.1), false);
  const double masses[] = {1e3, 1.0, 1e-3};
  std::string parent = "base";
  for (int k = 0; k < 3; ++k) {
    ModelBuilder::JointSpec j;
    j.name = "j" + std::to_string(k);
    j.axis = k % 2 ? Vec3::UnitX() : Vec3::UnitY();
    j.placement = Transform(Mat3::Identity(), Vec3(0, 0, 0.3));
    const std::string link = "l" + std::to_string(k);
    b.addLink(parent, j, link, box(masses[k], 0.3));
    parent = link;
  }
  const Model m = b.build();
  Data d(m);
  VecX q(3), v(3), tau(3);
  q << 0.3, -1.2, 2.0;
  v << 0.5, -2.0, 3.0;
  tau << 10.0, 0.1, 1e-4;
  const VecX qdd = aba(m, d, q, v, tau);
  ASSERT_TRUE(qdd.allFinite());
  const VecX back = rnea(m, d, q, v, qdd);
  for (int i = 0; i < 3; ++i) EXPECT_LE(std::abs(back[i] - tau[i]), 1e-9 * std::max(1.0, std::abs(tau[i]))) << i;
  crba(m, d, q);
  const MatX M = d.M.selfadjointView<Eigen::Upper>();
  const VecX bias = rnea(m, d, q, v, VecX::Zero(3));
  EXPECT_LE((M * qdd + bias - tau).cwiseAbs().maxCoeff(), 1e-9 * 10.0);
  // The eigenvalues of M span the mass ratio; it stays positive definite.
  const Eigen::SelfAdjointEigenSolver<MatX> eig(M);
  EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
  EXPECT_GT(eig.eigenvalues().maxCoeff() / eig.eigenvalues().minCoeff(), 1e5);
}

// The humanoid with its legs fully stretched (knees at their lower limit 0,
// a kinematic singularity of the leg) stands under the balance controller.
TEST(Faults, StretchedLegsAtTheirLimitStand) {
  std::string text = readWhole(testData("scenarios/humanoid_stand.yaml"));
  text = text.substr(0, text.find("motion:"));  // no arm motion, no push
  text.replace(text.find("duration: 1.0"), 13, "duration: 0.3");
  text.replace(text.find("initial: {settle: true}"), 23,
               "initial: {settle: true, joints: {l_knee_pitch: 0, r_knee_pitch: 0}}");
  scenario::Runner run(scenario::parseScenarioText(text, "stretched.yaml", std::string(FULCRUM_TEST_DATA) + "/scenarios"));
  EXPECT_EQ(runToEnd(run), "");
}

// Initial joint angles at a limit run; beyond a limit they are refused naming
// the joint, the value and the limits (the simulator has no joint stops).
TEST(Faults, InitialJointsBeyondTheirLimitsAreRefused) {
  const std::string base = "robot: {urdf: ../../../robots/models/pendulum_foot.urdf, floating: false}\n"
                           "physics: {dt: 0.001, duration: 0.05}\noutputs: {sticks_every: 0}\n";
  scenario::Runner at(scenarioText(base + "initial: {joints: {knee: 2.0}}\n"));
  EXPECT_EQ(runToEnd(at), "");
  try {
    scenario::Runner beyond(scenarioText(base + "initial: {joints: {knee: 2.5}}\n"));
    ADD_FAILURE() << "no error";
  } catch (const scenario::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("edge.yaml: initial.joints.knee: 2.5 is outside the joint limits [-2, 2]"),
              std::string::npos)
        << e.what();
  }
}

// The smallest and the largest dt the scenario format allows both run; just
// outside them is refused; a run that blows up names the step, the time and
// the quantity.
TEST(Faults, ExtremeStepsRunOrAreRefusedAndDivergenceIsNamed) {
  const std::string base = "robot: {urdf: ../../../robots/models/pendulum_foot.urdf}\n"
                           "contact:\n  soles:\n    - {name: sole, frame: foot, length: 0.1, width: 0.05}\n"
                           "initial: {settle: true}\noutputs: {sticks_every: 0}\n";
  scenario::Runner tiny(scenarioText(base + "physics: {dt: 1e-6, duration: 0.002}\n"));
  EXPECT_EQ(tiny.plannedSteps(), 2000);
  EXPECT_EQ(runToEnd(tiny), "");
  scenario::Runner large(scenarioText(base + "physics: {dt: 0.01, duration: 0.5}\n"));
  const std::string err = runToEnd(large);
  if (!err.empty()) {  // allowed to diverge, but it must say where and what
    EXPECT_EQ(err.rfind("simulation diverged at step ", 0), 0u) << err;
    EXPECT_NE(err.find(", t = "), std::string::npos) << err;
  }
  for (const char* bad : {"1e-7", "0.0100001"}) {
    try {
      scenario::Runner r(scenarioText(base + "physics: {dt: " + std::string(bad) + ", duration: 0.1}\n"));
      ADD_FAILURE() << "dt " << bad << " accepted";
    } catch (const scenario::ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find("physics.dt: expected at "), std::string::npos) << e.what();
    }
  }
  // An absurdly stiff sole at 10 ms explodes: the message names the step,
  // the time and the entry that left its bounds.
  scenario::Runner boom(scenario::loadScenario(testData("sim/diverge.yaml")));
  const std::string e = runToEnd(boom);
  ASSERT_FALSE(e.empty());
  EXPECT_EQ(e.rfind("simulation diverged at step ", 0), 0u) << e;
  EXPECT_NE(e.find(" s: "), std::string::npos) << e;
  EXPECT_TRUE(e.find("v of ") != std::string::npos || e.find("q of ") != std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
}

}  // namespace
}  // namespace fulcrum::test
