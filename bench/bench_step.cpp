// World::step() cost for standing humanoids, and its split.
//
// Cases (each standing on a StaticGround after 1 s of settling):
//   g1             Unitree G1 (29 DoF) from the shared robots folder, floating
//   pendulum_foot  the bundled double inverted pendulum (robots/models), floating
// Every movable joint has a position-mode servo holding q = 0 (k_pos = 50 /s, J = M_jj) and an armature of
// kArmature (URDF cannot express reflected rotor inertia; without it the light
// distal links make the explicit velocity loop unstable at dt = 0.25 ms, see
// docs/simulation.md). Each foot carries a 2 x 2 sole rectangle under the foot
// link, sized from the URDF's collision geometry. The shared robots are skipped
// (with a note) when their folder is absent.
//
// Benchmarks, ns per call, for each case:
//   STEP_EULER / STEP_RK4   a full World::step() (sensing and control every 4th step)
//   CONTACT                 ContactModel::compute on the settled kinematics
//   FK                      forwardKinematics(q, v)
//   FK_ABA                  forwardKinematics(q, v) + abaWithKinematics(v, tau, fext)
// One Euler step runs one evaluation (FK + contact + servo torques + ABA) plus
// the integration; an RK4 step runs four evaluations. The settled checkpoint is
// restored every 2048 steps (outside the timing) so the robot stays standing.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "fulcrum/engine/engine.h"
#include "fulcrum/sim/world.h"
#include "fulcrum/robots/urdf_loader.h"

using namespace fulcrum;

namespace {

constexpr double kArmature = 0.1;  // [kg m^2] assumed reflected rotor inertia per joint

struct FootSpec {
  std::string link;
  Vec3 centre;          // sole centre in the link frame
  double length, width;
};

struct Case {
  std::string name;
  std::string path;
  std::vector<FootSpec> feet;
  // Built:
  std::unique_ptr<sim::World> euler, rk4;
  sim::SimState settled;
  std::unique_ptr<Data> data;            // kinematics of the settled state
  std::vector<sim::ContactPointState> points;
  std::vector<Force> fext;
  std::vector<sim::SoleWrench> wrenches;
  VecX tau;
  bool standing = false;
};

std::string robotsDir() {
  if (const char* env = std::getenv("FULCRUM_ROBOTS_DIR")) return env;
  return FULCRUM_SHARED_ROBOTS;
}

std::unique_ptr<sim::World> makeWorld(const Model& model, const std::vector<FootSpec>& feet, sim::Integrator integ) {
  std::vector<sim::SoleSpec> soles;
  for (const FootSpec& f : feet) {
    sim::SoleSpec s;
    s.name = f.link + "_sole";
    s.frame = f.link;
    s.placement = Transform(Mat3::Identity(), f.centre);
    s.length = f.length;
    s.width = f.width;
    soles.push_back(s);
  }
  std::vector<sim::ActuatorSpec> acts;
  for (const std::string& j : model.joint_names) {
    sim::ActuatorSpec a;
    a.joint = j;
    a.mode = sim::ActuatorMode::Position;
    acts.push_back(a);
  }
  sim::WorldConfig cfg;
  cfg.integrator = integ;
  return std::make_unique<sim::World>(model, std::make_shared<sim::StaticGround>(), soles, acts, cfg);
}

// Loads, places the soles on the ground, settles 1 s with Euler, keeps the state.
bool build(Case& c) {
  Model model;
  try {
    model = robots::loadUrdfFile(c.path, robots::UrdfOptions{true}).model;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_step: skipping %s: %s\n", c.name.c_str(), e.what());
    return false;
  }
  for (int j = 0; j < model.njoints; ++j) model.armature[model.jointV(j)] = kArmature;
  c.euler = makeWorld(model, c.feet, sim::Integrator::SemiImplicitEuler);
  c.rk4 = makeWorld(model, c.feet, sim::Integrator::RK4);
  // Lowest sole centre at q = 0 with the base at the origin: lift the base by it.
  Data d(model);
  VecX q = model.neutral();
  forwardKinematics(model, d, q);
  updateFramePlacements(model, d);
  double zmin = 1e300;
  for (const FootSpec& f : c.feet) zmin = std::min(zmin, d.oMf[model.frameIndex(f.link)].actPoint(f.centre).z());
  q[2] = -zmin;
  sim::World& w = *c.euler;
  w.reset(q, VecX::Zero(model.nv));
  try {
    for (int i = 0; i < 4000; ++i) w.stepOrThrow();
  } catch (const sim::SimulationError& e) {
    std::fprintf(stderr, "bench_step: %s diverged while settling: %s\n", c.name.c_str(), e.what());
    return false;
  }
  c.settled = w.save();
  double fn = 0.0;
  int touching = 0;
  for (const sim::SoleWrench& s : w.soleWrenches()) {
    fn += s.normal_force;
    touching += s.points_in_contact;
  }
  const double weight = model.totalMass() * 9.81;
  c.standing = std::abs(fn / weight - 1.0) < 0.05 && touching == 4 * static_cast<int>(c.feet.size());
  std::fprintf(stderr,
               "bench_step: %-14s nq=%3d nv=%3d  settled 1 s: base z %.4f m (start %.4f), sole load %.1f N of weight "
               "%.1f N, %d of %zu sole points in contact, |v| max %.2e%s\n",
               c.name.c_str(), model.nq, model.nv, w.state().q[2], q[2], fn, weight, touching, 4 * c.feet.size(),
               w.state().v.cwiseAbs().maxCoeff(), c.standing ? "" : "  <-- NOT STANDING");
  c.rk4->restore(c.settled);
  // Pieces: the settled kinematics and the servo torques of the last step.
  c.data = std::make_unique<Data>(w.model());
  forwardKinematics(w.model(), *c.data, c.settled.q, c.settled.v);
  c.points = c.settled.contact;
  c.fext.assign(w.model().nb, Force::Zero());
  c.wrenches.assign(c.feet.size(), sim::SoleWrench());
  c.tau = w.jointTorques();
  return true;
}

void registerCase(Case* c) {
  auto steps = [c](benchmark::State& st, sim::World* w) {
    w->restore(c->settled);
    long k = 0;
    for (auto _ : st) {
      w->stepOrThrow();
      if (++k == 2048) {
        st.PauseTiming();
        w->restore(c->settled);
        k = 0;
        st.ResumeTiming();
      }
    }
    st.counters["nv"] = w->model().nv;
    st.counters["contact_points"] = w->contact().numPoints();
    st.counters["standing"] = c->standing ? 1 : 0;
  };
  benchmark::RegisterBenchmark(("STEP_EULER/" + c->name).c_str(), [c, steps](benchmark::State& st) { steps(st, c->euler.get()); })
      ->Unit(benchmark::kNanosecond);
  benchmark::RegisterBenchmark(("STEP_RK4/" + c->name).c_str(), [c, steps](benchmark::State& st) { steps(st, c->rk4.get()); })
      ->Unit(benchmark::kNanosecond);
  benchmark::RegisterBenchmark(("CONTACT/" + c->name).c_str(),
                               [c](benchmark::State& st) {
                                 const sim::World& w = *c->euler;
                                 sim::StaticGround ground;
                                 for (auto _ : st) {
                                   w.contact().compute(w.model(), *c->data, ground, 0.0, c->points, false, c->fext,
                                                       c->wrenches);
                                   benchmark::DoNotOptimize(c->wrenches.data());
                                   benchmark::ClobberMemory();
                                 }
                               })
      ->Unit(benchmark::kNanosecond);
  benchmark::RegisterBenchmark(("FK/" + c->name).c_str(),
                               [c](benchmark::State& st) {
                                 const Model& m = c->euler->model();
                                 for (auto _ : st) {
                                   forwardKinematics(m, *c->data, c->settled.q, c->settled.v);
                                   benchmark::DoNotOptimize(c->data->hg);
                                   benchmark::ClobberMemory();
                                 }
                               })
      ->Unit(benchmark::kNanosecond);
  benchmark::RegisterBenchmark(("FK_ABA/" + c->name).c_str(),
                               [c](benchmark::State& st) {
                                 const Model& m = c->euler->model();
                                 // The contact wrenches of the settled state, as step() passes them.
                                 c->euler->contact().compute(m, *c->data, sim::StaticGround(), 0.0, c->points, false,
                                                             c->fext, c->wrenches);
                                 for (auto _ : st) {
                                   forwardKinematics(m, *c->data, c->settled.q, c->settled.v);
                                   benchmark::DoNotOptimize(abaWithKinematics(m, *c->data, c->settled.v, c->tau, &c->fext).data());
                                   benchmark::ClobberMemory();
                                 }
                               })
      ->Unit(benchmark::kNanosecond);
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;

  const std::string root = robotsDir();
  std::vector<std::unique_ptr<Case>> cases;
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_directory(root, ec)) {
    // G1's sole rectangle from its four foot contact spheres in the URDF
    // (x -0.05..0.12, y +-0.025..0.03, z -0.03, radius 0.005). (H1 is left out: at
    // q = 0 under these servos it tips over within 2 s, so it would not stand.)
    auto g1 = std::make_unique<Case>();
    g1->name = "g1";
    g1->path = root + "/g1/g1_29dof_rev_1_0.urdf";
    for (const char* l : {"left_ankle_roll_link", "right_ankle_roll_link"}) g1->feet.push_back({l, Vec3(0.035, 0, -0.035), 0.17, 0.05});
    if (fs::exists(g1->path, ec)) cases.push_back(std::move(g1));
    else std::fprintf(stderr, "bench_step: no %s; skipped\n", g1->path.c_str());
  } else {
    std::fprintf(stderr, "bench_step: no robots folder at %s; g1 skipped\n", root.c_str());
  }
  auto pend = std::make_unique<Case>();
  pend->name = "pendulum_foot";
  pend->path = std::string(FULCRUM_SOURCE_DIR) + "/robots/models/pendulum_foot.urdf";
  pend->feet.push_back({"foot", Vec3::Zero(), 0.10, 0.05});
  cases.push_back(std::move(pend));

  std::vector<Case*> built;
  for (auto& c : cases)
    if (build(*c)) built.push_back(c.get());
  for (Case* c : built) registerCase(c);
  benchmark::AddCustomContext("fulcrum_robots_dir", root);
  benchmark::AddCustomContext("fulcrum_step_dt", "0.00025");
  benchmark::AddCustomContext("fulcrum_armature", std::to_string(kArmature));
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
