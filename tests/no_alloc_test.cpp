// No algorithm call touches the heap: a replaced global operator new and an
// interposed malloc family (tests/alloc_counter.h) count allocations while
// the calls run.
#include <atomic>
#include <cstdlib>
#include <new>
#include <random>
#include <set>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "fulcrum/scenario/scenario.h"

#include "alloc_counter.h"
#include "test_util.h"

namespace fulcrum::test {
namespace {

void checkModel(const Model& m, const std::string& name) {
  Data d(m);
  std::mt19937_64 rng(11);
  const VecX q = randomConfiguration(m, rng), v = randomVector(m.nv, rng), a = randomVector(m.nv, rng);
  const VecX tau = randomVector(m.nv, rng);
  std::vector<Force> fext(m.nb);
  VecX b = randomVector(m.nv, rng);
  double sink = 0.0;

  // The counter must see an allocation: proves the hook works in this binary,
  // for operator new and for Eigen's data buffers (Eigen allocates them with
  // malloc, which a hook on operator new alone would miss).
  {
    AllocCounter c;
    VecX* p = new VecX(VecX::Zero(m.nv + 1));
    const long n = c.stop();
    delete p;
    ASSERT_GE(n, 2);  // the VecX object and its buffer
  }
  {
    AllocCounter c;
    Eigen::VectorXd buffer(40);
    Eigen::MatrixXd matrix(30, 30);
    buffer.setZero();
    matrix.setZero();
    const long n = c.stop();
    ASSERT_EQ(n, 2) << "Eigen's two data buffers";
  }

  AllocCounter c;
  forwardKinematics(m, d, q);
  forwardKinematics(m, d, q, v);
  forwardKinematics(m, d, q, v, a);
  updateFramePlacements(m, d);
  for (int f = 0; f < static_cast<int>(m.frames.size()); ++f) {
    frameJacobian(m, d, f);
    sink += frameVelocityWorldAligned(m, d, f).m[0] + frameAccelerationWorldAligned(m, d, f).m[1];
  }
  rnea(m, d, q, v, a);
  rnea(m, d, q, v, a, &fext);
  nonLinearEffects(m, d, q, v);
  generalizedGravity(m, d, q);
  crba(m, d, q);
  factorLTDL(m, d);
  solveLTDL(m, d, b);
  aba(m, d, q, v, tau);
  aba(m, d, q, v, tau, &fext);
  computeCentroidalMomentum(m, d, q, v);
  centroidalMomentumMatrix(m, d, q);
  centerOfMass(m, d, q);
  sink += kineticEnergy(m, d, q, v) + potentialEnergy(m, d, q);
  sink += angularMomentumAbout(d, Vec3(0.1, 0.2, 0.3)).norm();
  const long n = c.stop();
  EXPECT_EQ(n, 0) << name << ": heap allocations inside algorithm calls";
  EXPECT_TRUE(std::isfinite(sink));
}

TEST(NoAlloc, RandomTrees) {
  std::mt19937_64 rng(1);
  for (bool floating : {false, true}) checkModel(randomTree(25, rng, floating), floating ? "tree floating" : "tree fixed");
}

TEST(NoAlloc, SharedRobots) {
  FULCRUM_SKIP_WITHOUT_SHARED();
  for (const std::string& path : sharedUrdfs())
    for (bool floating : {false, true}) checkModel(robots::loadUrdf(path, floating), path);
}

// The per-tick outputs of `fulcrum run` (scenario::RunOutputs: the tick
// kinematics with the support hull, signals.csv and sticks.csv streamed to
// their files, the metrics, the log) hang off the step loop without
// allocating: every step's window after a warm-up of two ticks (the
// observers' beforeStep, the step, their onStep) is counted by a pair of
// observers placed first and last. The run goes through a push, the motion
// and a sticks sample (0.25 s).
TEST(NoAlloc, RunOutputsPerTick) {
  struct Start : scenario::RunObserver {
    void beforeStep(const scenario::Runner& r) override {
      if (r.stepCount() >= 8) alloc::counting = true;
    }
  } start;
  struct Stop : scenario::RunObserver {
    long counted = 0;
    void onStep(const scenario::Runner&) override {
      if (alloc::counting.load()) ++counted;
      alloc::counting = false;
    }
  } stop;
  scenario::ScenarioSpec spec = scenario::loadScenario(std::string(FULCRUM_TEST_DATA) + "/scenarios/humanoid_stand.yaml");
  scenario::setDuration(spec, 0.3);
  scenario::Runner r(spec);
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("fulcrum_noalloc_outputs_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  scenario::RunOutputs outputs(r, (dir / "run.flog").string(), "", dir.string());
  std::vector<scenario::RunObserver*> obs{&start};
  for (scenario::RunObserver* o : outputs.observers()) obs.push_back(o);
  obs.push_back(&stop);
  alloc::count = 0;
  ASSERT_EQ(r.run(obs), sim::StepStatus::Ok);
  alloc::counting = false;
  EXPECT_EQ(stop.counted, r.plannedSteps() - 8);
  EXPECT_EQ(alloc::count.load(), 0) << "heap allocations while stepping with the outputs of fulcrum run";
  // The outputs were written: 300 ticks of signals, two sticks samples.
  std::ifstream csv(dir / "signals.csv");
  long lines = 0;
  for (std::string l; std::getline(csv, l);) ++lines;
  EXPECT_EQ(lines, 1 + 300);
  std::ifstream sticks(dir / "sticks.csv");
  std::set<std::string> times;
  std::string l;
  std::getline(sticks, l);
  for (; std::getline(sticks, l);) times.insert(l.substr(0, l.find(',')));
  EXPECT_EQ(times, (std::set<std::string>{"0", "0.25"}));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace fulcrum::test
