// Per-robot benchmarks of the rigid-body algorithms.
//
// Every robot folder in the shared robots directory (FULCRUM_SHARED_ROBOTS, or
// the environment variable FULCRUM_ROBOTS_DIR) is loaded once, with a floating
// base except for the fixed-base models (panda, double_pendulum). For each
// robot x algorithm a benchmark named "<ALGO>/<robot>" is registered; each
// iteration runs one call on the next state of a pool of 256 seeded random
// states. Without the robots folder, nothing is registered (and a note says so).
//
//   FK          forwardKinematics(q, v)   (poses, velocities, in-pass centroidal momentum)
//   RNEA        rnea(q, v, a)
//   CRBA        crba(q)
//   ABA         aba(q, v, tau)
//   CENTROIDAL  computeCentroidalMomentum(q, v)   (from scratch)
//   CMM         centroidalMomentumMatrix(q)       (Ag, 6 x nv)
//   CRBA_LTDL   crba(q) + factorLTDL + solveLTDL(tau)   (forward dynamics via M)
//   RNEA_NOCOM  rnea(q, v, a) without its in-pass centroidal sums (engine_hooks.h)
//   FK_NOMOM    forwardKinematics(q, v) without each body's momentum: poses and
//               velocities only, the work of Pinocchio's forwardKinematics(q, v)
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "bench/bench_util.h"
#include "bench/engine_hooks.h"
#include "fulcrum/engine/engine.h"
#include "fulcrum/robots/urdf_loader.h"

namespace fb = fulcrum::bench;
using namespace fulcrum;

namespace {

struct RobotCase {
  std::string name;  // folder name, e.g. "g1"
  std::string path;
  Model model;
  std::unique_ptr<Data> data;
  std::vector<fb::State> pool;
  VecX scratch;  // right-hand side for solveLTDL
};

bool isFixedBase(const std::string& name) { return name == "panda" || name == "double_pendulum"; }

std::string robotsDir() {
  if (const char* env = std::getenv("FULCRUM_ROBOTS_DIR")) return env;
  return FULCRUM_SHARED_ROBOTS;
}

// One URDF per robot folder; the folder name names the robot.
std::vector<std::unique_ptr<RobotCase>> loadRobots(const std::string& root) {
  namespace fs = std::filesystem;
  std::vector<std::unique_ptr<RobotCase>> out;
  std::error_code ec;
  if (!fs::is_directory(root, ec)) {
    std::fprintf(stderr, "bench: no robots folder at %s; robot benchmarks skipped\n", root.c_str());
    return out;
  }
  std::vector<fs::path> dirs;
  for (const auto& e : fs::directory_iterator(root, ec))
    if (e.is_directory()) dirs.push_back(e.path());
  std::sort(dirs.begin(), dirs.end());
  for (const fs::path& dir : dirs) {
    std::vector<fs::path> urdfs;
    for (const auto& f : fs::directory_iterator(dir, ec))
      if (f.path().extension() == ".urdf") urdfs.push_back(f.path());
    if (urdfs.empty()) continue;
    std::sort(urdfs.begin(), urdfs.end());
    auto rc = std::make_unique<RobotCase>();
    rc->name = dir.filename().string();
    rc->path = urdfs.front().string();
    try {
      rc->model = robots::loadUrdfFile(rc->path, robots::UrdfOptions{!isFixedBase(rc->name)}).model;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "bench: skipping %s: %s\n", rc->name.c_str(), e.what());
      continue;
    }
    rc->data = std::make_unique<Data>(rc->model);
    rc->pool = fb::makeStatePool(rc->model);
    rc->scratch = VecX::Zero(rc->model.nv);
    out.push_back(std::move(rc));
  }
  return out;
}

// Cheap consistency check before timing, so the numbers are of working code:
// rnea(q, v, aba(q, v, tau)) == tau on the joints, and CRBA+LTDL == ABA.
void sanityCheck(RobotCase& rc) {
  const Model& m = rc.model;
  Data& d = *rc.data;
  double err_rnea = 0.0, err_ltdl = 0.0;
  for (int s = 0; s < 4; ++s) {
    const fb::State& st = rc.pool[s];
    VecX tau = st.tau;
    if (m.floating) tau.head<6>().setZero();
    const VecX ddq = aba(m, d, st.q, st.v, tau);
    const VecX t2 = rnea(m, d, st.q, st.v, ddq);
    err_rnea = std::max(err_rnea, (t2 - tau).cwiseAbs().maxCoeff());
    const VecX b = tau - nonLinearEffects(m, d, st.q, st.v);
    crba(m, d, st.q);
    factorLTDL(m, d);
    VecX x = b;
    solveLTDL(m, d, x);
    err_ltdl = std::max(err_ltdl, (x - ddq).cwiseAbs().maxCoeff() / (1.0 + ddq.cwiseAbs().maxCoeff()));
  }
  const bool ok = err_rnea < 1e-6 && err_ltdl < 1e-6;
  std::fprintf(stderr, "bench: %-16s nb=%3d nq=%3d nv=%3d  |rnea(aba)-tau|=%.1e  |ltdl-aba|=%.1e%s\n",
               rc.name.c_str(), m.nb, m.nq, m.nv, err_rnea, err_ltdl, ok ? "" : "  <-- INCONSISTENT");
}

template <class F>
void registerOne(const std::string& algo, RobotCase* rc, F call) {
  benchmark::RegisterBenchmark((algo + "/" + rc->name).c_str(),
                               [rc, call](benchmark::State& st) {
                                 const Model& m = rc->model;
                                 Data& d = *rc->data;
                                 std::size_t k = 0;
                                 for (auto _ : st) {
                                   const fb::State& s = rc->pool[k];
                                   k = (k + 1) & (fb::kPoolSize - 1);
                                   call(m, d, s, rc->scratch);
                                   benchmark::ClobberMemory();
                                 }
                                 st.counters["nv"] = m.nv;
                                 st.counters["nb"] = m.nb;
                               })
      ->Unit(benchmark::kNanosecond);
}

void registerRobot(RobotCase* rc) {
  registerOne("FK", rc, [](const Model& m, Data& d, const fb::State& s, VecX&) {
    forwardKinematics(m, d, s.q, s.v);
    benchmark::DoNotOptimize(d.hg);
  });
  registerOne("RNEA", rc, [](const Model& m, Data& d, const fb::State& s, VecX&) {
    benchmark::DoNotOptimize(rnea(m, d, s.q, s.v, s.a).data());
  });
  registerOne("CRBA", rc, [](const Model& m, Data& d, const fb::State& s, VecX&) {
    benchmark::DoNotOptimize(crba(m, d, s.q).data());
  });
  registerOne("ABA", rc, [](const Model& m, Data& d, const fb::State& s, VecX&) {
    benchmark::DoNotOptimize(aba(m, d, s.q, s.v, s.tau).data());
  });
  registerOne("CENTROIDAL", rc, [](const Model& m, Data& d, const fb::State& s, VecX&) {
    benchmark::DoNotOptimize(computeCentroidalMomentum(m, d, s.q, s.v));
  });
  registerOne("CMM", rc, [](const Model& m, Data& d, const fb::State& s, VecX&) {
    benchmark::DoNotOptimize(centroidalMomentumMatrix(m, d, s.q).data());
  });
  registerOne("RNEA_NOCOM", rc, [](const Model& m, Data& d, const fb::State& s, VecX&) {
    benchmark::DoNotOptimize(detail::rneaWithoutCentroidal(m, d, s.q, s.v, s.a).data());
  });
  registerOne("FK_NOMOM", rc, [](const Model& m, Data& d, const fb::State& s, VecX&) {
    detail::forwardKinematicsWithoutMomentum(m, d, s.q, s.v);
    benchmark::DoNotOptimize(d.v.back());
  });
  registerOne("CRBA_LTDL", rc, [](const Model& m, Data& d, const fb::State& s, VecX& x) {
    crba(m, d, s.q);
    factorLTDL(m, d);
    x = s.tau;  // same size: no allocation
    solveLTDL(m, d, x);
    benchmark::DoNotOptimize(x.data());
  });
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;

  const std::string root = robotsDir();
  std::vector<std::unique_ptr<RobotCase>> robots = loadRobots(root);
  for (auto& rc : robots) {
    sanityCheck(*rc);
    registerRobot(rc.get());
  }
  benchmark::AddCustomContext("fulcrum_robots_dir", root);
  benchmark::AddCustomContext("fulcrum_state_pool", std::to_string(fb::kPoolSize));
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
