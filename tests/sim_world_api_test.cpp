// The World's embedding API: the step split for external controllers, the
// flat state, status instead of exceptions on divergence, and the validation
// of restored states.
#include <cmath>
#include <cstring>
#include <limits>

#include "alloc_counter.h"
#include "fulcrum/sim/world.h"
#include "test_util.h"

namespace fulcrum::test {
namespace {

// The foot-and-leg rig with the ankle at 0.05 rad, with sensor noise when seeded.
sim::World makeWorld(std::uint64_t noise_seed = 0) {
  sim::SensorNoise noise;
  if (noise_seed) {
    noise.seed = noise_seed;
    noise.encoder_position = 1e-3;
    noise.force = 0.5;
  }
  return footWithLegWorld(noise, 0.05);
}

// A stateful controller: a first-order filter of the ankle angle drives the
// position command towards zero, so the controller state matters.
class FilterController : public Controller {
 public:
  void update(const SensorReadings& s, Commands& c) override { c.value[0] = law(s.q[0], s.t); }
  std::size_t stateSize() const override { return 2; }
  void saveState(double* out) const override {
    out[0] = filt_;
    out[1] = static_cast<double>(n_);
  }
  void restoreState(const double* in) override {
    filt_ = in[0];
    n_ = static_cast<long>(in[1]);
  }
  // The same law, for an embedder's loop.
  double law(double q, double t) {
    filt_ = 0.9 * filt_ + 0.1 * q;
    ++n_;
    return -0.5 * filt_ + 0.01 * std::sin(2.0 * M_PI * t);
  }

 private:
  double filt_ = 0.0;
  long n_ = 0;
};

TEST(WorldApi, StepSplitWithAnExternalControllerIsBitIdenticalToARegisteredOne) {
  sim::World a = makeWorld(7), b = makeWorld(7);
  FilterController ca, cb;
  a.setController(&ca);
  for (int k = 0; k < 2000; ++k) {
    ASSERT_EQ(a.step(), sim::StepStatus::Ok);
    b.step1();
    b.step1();  // a second step1() is the same as one
    if (b.controlDue()) ASSERT_TRUE(b.setCommand(0, cb.law(b.sensors().q[0], b.sensors().t)));
    ASSERT_EQ(b.step2(), sim::StepStatus::Ok);
  }
  EXPECT_EQ(a.state().q, b.state().q);
  EXPECT_EQ(a.state().v, b.state().v);
  EXPECT_EQ(a.state().commands.value, b.state().commands.value);
  EXPECT_NE(a.state().commands.value[0], 0.0);
  // The hashes differ only by the registered controller's state.
  b.setController(&cb);
  EXPECT_EQ(a.stateHash(), b.stateHash());
}

TEST(WorldApi, StepTwoWithoutStepOneRunsItFirst) {
  sim::World a = makeWorld(), b = makeWorld();
  for (int k = 0; k < 300; ++k) {
    ASSERT_EQ(a.step(), sim::StepStatus::Ok);
    ASSERT_EQ(b.step2(), sim::StepStatus::Ok);
  }
  EXPECT_EQ(a.stateHash(), b.stateHash());
}

TEST(WorldApi, SetCommandRefusesBadInput) {
  sim::World w = makeWorld();
  EXPECT_FALSE(w.setCommand(1, 0.1));
  EXPECT_FALSE(w.setCommand(-1, 0.1));
  EXPECT_FALSE(w.setCommand(0, std::numeric_limits<double>::quiet_NaN()));
  EXPECT_FALSE(w.setCommand(0, 0.1, std::numeric_limits<double>::infinity()));
  EXPECT_EQ(w.commands().value[0], 0.0);
  EXPECT_TRUE(w.setCommand(0, 0.1, 0.2));
  EXPECT_EQ(w.commands().value[0], 0.1);
  EXPECT_EQ(w.commands().rate[0], 0.2);
}

TEST(WorldApi, FlatStateRoundTripsAndBranches) {
  sim::World w = makeWorld(11);
  FilterController c;
  w.setController(&c);
  for (int k = 0; k < 777; ++k) ASSERT_EQ(w.step(), sim::StepStatus::Ok);  // mid control period
  const std::size_t n = w.stateSize();
  // step, t, q, v, 4 per contact point, 2 per actuator, rng, sensors, controller.
  const Model& m = w.model();
  const std::size_t np = static_cast<std::size_t>(w.contact().numPoints());
  EXPECT_EQ(n, 2 + m.nq + m.nv + 4 * np + 2 + 2 + (1 + 2 * m.njoints + 7 + 14) + 2);
  std::vector<double> x(n), y(n);
  w.getState(x.data());
  EXPECT_EQ(x[0], 777.0);
  EXPECT_EQ(x[1], w.state().t);
  const std::uint64_t h0 = w.stateHash();
  for (int k = 0; k < 500; ++k) ASSERT_EQ(w.step(), sim::StepStatus::Ok);
  const std::uint64_t h1 = w.stateHash();
  ASSERT_NE(h0, h1);
  ASSERT_TRUE(w.setState(x.data(), n)) << w.lastError();
  EXPECT_EQ(w.stateHash(), h0);
  w.getState(y.data());
  for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(std::memcmp(&x[i], &y[i], sizeof(double)), 0) << "entry " << i;
  for (int k = 0; k < 500; ++k) ASSERT_EQ(w.step(), sim::StepStatus::Ok);
  EXPECT_EQ(w.stateHash(), h1);  // the branch replays bit for bit (noise generator included)

  // A second world branched from the same flat state.
  sim::World other = makeWorld(11);
  FilterController c2;
  other.setController(&c2);
  ASSERT_TRUE(other.setState(x.data(), n)) << other.lastError();
  for (int k = 0; k < 500; ++k) ASSERT_EQ(other.step(), sim::StepStatus::Ok);
  EXPECT_EQ(other.stateHash(), h1);
}

TEST(WorldApi, SetStateValidatesAndLeavesTheStateOnFailure) {
  sim::World w = makeWorld();
  for (int k = 0; k < 10; ++k) ASSERT_EQ(w.step(), sim::StepStatus::Ok);
  const std::size_t n = w.stateSize();
  std::vector<double> x(n);
  w.getState(x.data());
  const std::uint64_t h = w.stateHash();
  auto refused = [&](std::vector<double> bad, std::size_t size, const std::string& needle) {
    EXPECT_FALSE(w.setState(bad.data(), size));
    EXPECT_NE(w.lastError().find(needle), std::string::npos) << w.lastError();
    EXPECT_EQ(w.stateHash(), h);
  };
  refused(x, n - 1, "values given");
  std::vector<double> b = x;
  b[2 + 7] = std::numeric_limits<double>::quiet_NaN();  // q of the ankle
  refused(b, n, "joint 'ankle' is not finite");
  b = x;
  b[2 + 3] = 2.0;  // quaternion w
  refused(b, n, "quaternion norm");
  b = x;
  b[0] = 1.5;
  refused(b, n, "step");
  b = x;
  b[2 + 8 + 7 + 3] = 5.0;  // first contact point's status
  refused(b, n, "status");
  EXPECT_TRUE(w.setState(x.data(), n));
}

// The message of the std::invalid_argument f throws ("no exception" if none).
template <class F>
std::string invalidArgument(F f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no exception";
}

TEST(WorldApi, RestoreValidatesTheState) {
  sim::World w = makeWorld();
  sim::SimState s = w.save();
  s.q[7] = std::numeric_limits<double>::infinity();
  EXPECT_NE(invalidArgument([&] { w.restore(s); }).find("joint 'ankle' is not finite"), std::string::npos) << invalidArgument([&] { w.restore(s); });
  s = w.save();
  s.q[3] = 0.5;
  EXPECT_NE(invalidArgument([&] { w.restore(s); }).find("quaternion norm"), std::string::npos) << invalidArgument([&] { w.restore(s); });
  s = w.save();
  s.v.resize(3);
  EXPECT_NE(invalidArgument([&] { w.restore(s); }).find("v has size 3"), std::string::npos) << invalidArgument([&] { w.restore(s); });
}

std::vector<double> flatState(const sim::World& w) {
  std::vector<double> x(w.stateSize());
  w.getState(x.data());
  return x;
}

TEST(WorldApi, DivergenceIsAStatusAndKeepsTheLastGoodState) {
  // Sensor noise and a stateful controller, the sole touching down on the
  // diverging step: step1 sets anchors and statuses, reads (noisy) sensors, the
  // controller updates; all of it must be undone.
  sim::World w = makeWorld(7);
  FilterController c;
  w.setController(&c);
  VecX q = w.state().q, v = VecX::Zero(w.model().nv);
  v[6] = 2.0e3;  // the ankle far above the divergence guard's velocity
  w.reset(q, v);
  const std::vector<double> x0 = flatState(w);
  const std::uint64_t h0 = w.stateHash();
  EXPECT_EQ(w.step(), sim::StepStatus::Diverged);
  EXPECT_NE(w.lastError().find("diverged at step 1"), std::string::npos) << w.lastError();
  EXPECT_NE(w.lastError().find("joint 'ankle'"), std::string::npos) << w.lastError();
  EXPECT_EQ(w.stateHash(), h0);
  EXPECT_EQ(flatState(w), x0);  // held sensors too (not in the hash)
  EXPECT_EQ(w.state().step, 0);
  EXPECT_THROW(w.stepOrThrow(), sim::SimulationError);
  EXPECT_EQ(w.stateHash(), h0);
  // The split: commands written between step1 and step2 are undone as well.
  w.setController(nullptr);
  w.step1();
  ASSERT_TRUE(w.setCommand(0, 0.3));
  EXPECT_EQ(w.step2(), sim::StepStatus::Diverged);
  w.setController(&c);
  EXPECT_EQ(w.stateHash(), h0);
  EXPECT_EQ(flatState(w), x0);
}

// A pending wrench (applied, or left by a diverged step) does not survive
// reset, restore or setState: the future depends on the state alone.
TEST(WorldApi, PendingWrenchIsDroppedByResetRestoreAndSetState) {
  const Force push(Vec3::Zero(), Vec3(30.0, 0.0, 0.0));
  auto run = [](sim::World& w, int n) {
    for (int k = 0; k < n; ++k) EXPECT_EQ(w.step(), sim::StepStatus::Ok);
    return w.stateHash();
  };
  sim::World ref = makeWorld(3);
  run(ref, 100);
  const std::vector<double> x = flatState(ref);
  const sim::SimState ck = ref.save();
  const std::uint64_t h_ref = run(ref, 300);

  sim::World a = makeWorld(3);
  run(a, 100);
  a.applyExternalWrench(1, push);
  a.step1();
  ASSERT_TRUE(a.setState(x.data(), x.size()));
  EXPECT_EQ(run(a, 300), h_ref) << "setState";

  sim::World b = makeWorld(3);
  run(b, 100);
  b.applyExternalWrench(1, push);
  b.restore(ck);
  EXPECT_EQ(run(b, 300), h_ref) << "restore";

  // After a diverged step (its 1e9 N wrench stays pending), setState drops it.
  sim::World c = makeWorld(3);
  run(c, 100);
  c.applyExternalWrench(1, Force(Vec3::Zero(), Vec3(1e9, 0.0, 0.0)));
  ASSERT_EQ(c.step(), sim::StepStatus::Diverged);
  ASSERT_TRUE(c.setState(x.data(), x.size()));
  EXPECT_EQ(run(c, 300), h_ref) << "setState after a diverged step";

  sim::World d = makeWorld(3), fresh = makeWorld(3);
  const VecX q0 = d.state().q, v0 = d.state().v;
  run(d, 50);
  d.applyExternalWrench(1, push);
  d.reset(q0, v0);
  fresh.reset(q0, v0);
  EXPECT_EQ(run(d, 300), run(fresh, 300)) << "reset";
}

// stateSize, getState and stateHash are const and allocation-free, with a controller.
TEST(WorldApi, ConstQueriesDoNotAllocate) {
  sim::World w = makeWorld(7);
  FilterController c;
  w.setController(&c);
  for (int k = 0; k < 10; ++k) ASSERT_EQ(w.step(), sim::StepStatus::Ok);
  std::vector<double> x(w.stateSize());
  const sim::World& cw = w;
  std::uint64_t h = 0;
  std::size_t n = 0;
  AllocCounter counter;
  n = cw.stateSize();
  cw.getState(x.data());
  h = cw.stateHash();
  const long allocs = counter.stop();
  EXPECT_EQ(allocs, 0);
  EXPECT_EQ(n, x.size());
  EXPECT_EQ(x.back(), 3.0);  // the controller's update count (steps 0, 4, 8), last in the flat state
  EXPECT_EQ(h, w.stateHash());
}

TEST(WorldApi, RobotInterfaceDescribesActuatorsAndSoles) {
  sim::World w = makeWorld();
  const RobotInterface io = w.robotInterface();
  ASSERT_EQ(io.actuators.size(), 1u);
  EXPECT_EQ(io.actuators[0].joint, "ankle");
  EXPECT_EQ(io.actuators[0].mode, ActuatorMode::Position);
  ASSERT_EQ(io.soles.size(), 1u);
  EXPECT_EQ(io.soles[0].name, "sole");
  EXPECT_EQ(io.soles[0].sensor_frame, "sole");
  EXPECT_EQ(io.soles[0].length, 0.12);
  EXPECT_DOUBLE_EQ(io.control_period, 1e-3);
  EXPECT_EQ(io.actuatorIndex("ankle"), 0);
  EXPECT_EQ(io.actuatorIndex("knee"), -1);
  EXPECT_EQ(io.soleIndex("sole"), 0);
}

TEST(WorldApi, StepSplitAndFlatStateDoNotAllocate) {
  sim::World w = makeWorld(3);
  FilterController c;
  w.setController(&c);
  for (int k = 0; k < 10; ++k) ASSERT_EQ(w.step(), sim::StepStatus::Ok);
  std::vector<double> x(w.stateSize());
  AllocCounter counter;
  for (int k = 0; k < 200; ++k) {
    w.step1();
    if (w.controlDue()) w.setCommand(0, 0.01);
    if (w.step2() != sim::StepStatus::Ok) break;
    w.getState(x.data());
    if (!w.setState(x.data(), x.size())) break;  // the same state back: the run goes on unchanged
    (void)w.stateHash();
  }
  EXPECT_EQ(counter.stop(), 0);
}

}  // namespace
}  // namespace fulcrum::test
