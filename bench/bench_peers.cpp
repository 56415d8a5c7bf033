// Fulcrum and the peer engines side by side (docs/performance.md, docs/peers.md).
//
// Every engine runs through the same adapter interface (bench/peers/peer.h) on
// the same robots and states:
//   FD/<engine>/<robot>_<base>    setState + forward dynamics (joint torques)
//   ID/<engine>/<robot>_<base>    setState + inverse dynamics
//   M/<engine>/<robot>_<base>     setState + mass matrix
//   STEP/<engine>/<robot>_<base>  one contact-free step of 1 ms with the
//                                 engine's own integrator, from the state the
//                                 previous step left (a pool state is loaded
//                                 every 256 steps, so nothing is cached and
//                                 nothing drifts far)
//   SCALE_FD/<engine>/<shape><N>  FD on generated chains / binary trees of N
//                                 bodies (URDFs written to a temporary folder)
// FD/ID/M cycle through a pool of 64 seeded states: no engine sees the same
// input twice in a row. setState (the canonical -> engine conversion) is
// inside the timing for every engine alike; the conversions are O(n).
// Robots: NAO, G1, H1, Atlas, iCub from ../shared/robots (skipped when absent).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <unistd.h>

#include <benchmark/benchmark.h>

#include "bench/peers/generated_urdf.h"
#include "bench/peers/peer.h"

using namespace fulcrum;

namespace {

constexpr int kPool = 64;
constexpr double kDt = 1e-3;

struct Case {
  std::string urdf, label;
  bool floating;
  Model model;
  std::vector<peers::CanonicalState> pool;
  std::vector<VecX> tau, acc;
};

std::vector<std::unique_ptr<Case>>& cases() {
  static std::vector<std::unique_ptr<Case>> c;
  return c;
}

std::unique_ptr<Case> makeCase(const std::string& urdf, const std::string& label, bool floating) {
  auto c = std::make_unique<Case>();
  c->urdf = urdf;
  c->label = label;
  c->floating = floating;
  c->model = peers::loadFulcrumModel(urdf, floating);
  std::mt19937_64 rng(20240611 + (floating ? 1 : 0));
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const int nv = c->model.nv;
  for (int s = 0; s < kPool; ++s) {
    c->pool.push_back(peers::randomState(c->model, rng, 1.0));
    VecX t = VecX::Zero(nv), a(nv);
    for (int k = floating ? 6 : 0; k < nv; ++k) t[k] = U(rng);
    for (int k = 0; k < nv; ++k) a[k] = U(rng);
    c->tau.push_back(t);
    c->acc.push_back(a);
  }
  return c;
}

enum class Op { FD, ID, M, STEP };

std::map<std::pair<Case*, std::string>, std::unique_ptr<peers::Peer>>& loadedPeers() {
  static std::map<std::pair<Case*, std::string>, std::unique_ptr<peers::Peer>> m;
  return m;
}

void run(benchmark::State& st, Case* c, std::string engine, Op op) {
  // One loaded engine per (case, engine), kept across the runs Google
  // Benchmark makes (loading a model is not what is timed).
  std::unique_ptr<peers::Peer>& slot = loadedPeers()[{c, engine}];
  std::string err;
  if (!slot) slot = peers::makePeer(engine, peers::specFor(c->model, c->urdf), &err);
  if (!slot) {
    st.SkipWithError(err.c_str());
    return;
  }
  peers::Peer* p = slot.get();
  VecX out;
  MatX M;
  std::size_t i = 0;
  try {
    if (op == Op::STEP) {
      for (auto _ : st) {
        if ((i & 255u) == 0) p->setState(c->pool[(i >> 8) % kPool]);
        p->step(kDt);
        ++i;
      }
    } else {
      for (auto _ : st) {
        const std::size_t k = i++ % kPool;
        p->setState(c->pool[k]);
        switch (op) {
          case Op::FD: p->forwardDynamics(c->tau[k], out); benchmark::DoNotOptimize(out.data()); break;
          case Op::ID: p->inverseDynamics(c->acc[k], out); benchmark::DoNotOptimize(out.data()); break;
          default: p->massMatrix(M); benchmark::DoNotOptimize(M.data()); break;
        }
        benchmark::ClobberMemory();
      }
    }
  } catch (const std::exception& e) {
    st.SkipWithError(e.what());
    return;
  }
  st.counters["nv"] = c->model.nv;
}

}  // namespace

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  const fs::path shared(FULCRUM_SHARED_ROBOTS);
  const char* robots[] = {"nao", "g1", "h1", "atlas", "icub"};
  for (const char* r : robots) {
    std::error_code ec;
    if (!fs::is_directory(shared / r, ec)) continue;
    for (const auto& f : fs::directory_iterator(shared / r))
      if (f.path().extension() == ".urdf")
        for (bool fl : {false, true})
          cases().push_back(makeCase(f.path().string(), std::string(r) + (fl ? "_floating" : "_fixed"), fl));
  }
  if (cases().empty()) std::fprintf(stderr, "fulcrum_bench_peers: no robots in %s\n", shared.c_str());
  const std::size_t n_robot_cases = cases().size();

  const fs::path gen = fs::temp_directory_path() / ("fulcrum_bench_peers_" + std::to_string(::getpid()));
  fs::create_directories(gen);
  for (bool tree : {false, true})
    for (int n = 8; n <= 1024; n *= 2) {
      const std::string name = std::string(tree ? "tree" : "chain") + std::to_string(n);
      const fs::path p = gen / (name + ".urdf");
      std::ofstream(p) << peers::generatedUrdf(tree, n);
      cases().push_back(makeCase(p.string(), name, false));
    }

  const std::vector<std::string> engines = peers::availablePeers();
  for (std::size_t ci = 0; ci < cases().size(); ++ci) {
    Case* c = cases()[ci].get();
    const bool robot = ci < n_robot_cases;
    for (const std::string& e : engines) {
      // Capabilities are per engine, not per model: ask a loaded instance.
      std::string err;
      auto probe = peers::makePeer(e, peers::specFor(c->model, c->urdf), &err);
      if (!probe) continue;
      const unsigned caps = probe->capabilities();
      loadedPeers()[{c, e}] = std::move(probe);
      auto reg = [&](const char* tag, Op op) {
        benchmark::RegisterBenchmark((std::string(tag) + "/" + e + "/" + c->label).c_str(), run, c, e, op);
      };
      if (!robot) {
        if (caps & peers::kFD) reg("SCALE_FD", Op::FD);
        continue;
      }
      if (caps & peers::kFD) reg("FD", Op::FD);
      if (caps & peers::kID) reg("ID", Op::ID);
      if (caps & peers::kMassMatrix) reg("M", Op::M);
      if (caps & peers::kStep) reg("STEP", Op::STEP);
    }
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  loadedPeers().clear();  // before the engines' own statics (ODE's dCloseODE) go away
  std::error_code ec;
  fs::remove_all(gen, ec);
  return 0;
}
