// Driver for bench/floor.py: what bounds each rigid-body algorithm.
//
//   fulcrum_bench_floor clock
//       The core's clock from a chain of dependent integer additions (one
//       cycle each), and the time of one std::sin + std::cos pair, as used by
//       the revolute joints (minimum over many short rounds).
//   fulcrum_bench_floor run URDF ALGO CALLS [--fixed]
//       CALLS calls of ALGO (FK, FK_NOMOM, CENTROIDAL, RNEA, RNEA_NOCOM, CRBA,
//       ABA) on the benchmark's pool of seeded random states, inside
//       fulcrum_floor_loop (for `valgrind --tool=callgrind
//       --toggle-collect=fulcrum_floor_loop`). Prints the load addresses of the
//       engine library and of this program, and nb, nv, the joint count.
#include <dlfcn.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "bench/bench_util.h"
#include "bench/engine_hooks.h"
#include "fulcrum/engine/engine.h"
#include "fulcrum/robots/urdf_loader.h"

using namespace fulcrum;
namespace fb = fulcrum::bench;

namespace {

enum class Algo { FK, FK_NOMOM, CENTROIDAL, RNEA, RNEA_NOCOM, CRBA, ABA };

bool parseAlgo(const std::string& s, Algo& a) {
  const std::pair<const char*, Algo> names[] = {
      {"FK", Algo::FK},     {"FK_NOMOM", Algo::FK_NOMOM},     {"CENTROIDAL", Algo::CENTROIDAL},
      {"RNEA", Algo::RNEA}, {"RNEA_NOCOM", Algo::RNEA_NOCOM}, {"CRBA", Algo::CRBA},
      {"ABA", Algo::ABA}};
  for (const auto& [n, v] : names)
    if (s == n) {
      a = v;
      return true;
    }
  return false;
}

volatile double g_sink = 0.0;

double clockGHz() {
  using clk = std::chrono::steady_clock;
  constexpr std::uint64_t kIters = 250'000;  // x 16 dependent additions: ~1.5 ms a round
  double best = 1e300;
  // Short rounds, many of them: the minimum is a round that ran undisturbed
  // on a shared machine.
  for (int r = 0; r < 1000; ++r) {
    std::uint64_t x = 0;
    const auto t0 = clk::now();
    for (std::uint64_t i = 0; i < kIters; ++i) {
      asm volatile(
          "add $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\t"
          "add $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\t"
          "add $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\t"
          "add $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\tadd $1, %0"
          : "+r"(x));
    }
    const double ns = std::chrono::duration<double, std::nano>(clk::now() - t0).count();
    g_sink = g_sink + static_cast<double>(x);
    best = std::min(best, ns);
  }
  return 16.0 * static_cast<double>(kIters) / best;
}

double sinCosNs() {
  using clk = std::chrono::steady_clock;
  std::vector<double> x(4096);
  for (std::size_t k = 0; k < x.size(); ++k) x[k] = -2.5 + 5.0 * static_cast<double>(k) / x.size();
  double best = 1e300;
  for (int r = 0; r < 400; ++r) {
    double acc = 0.0;
    const auto t0 = clk::now();
    for (int rep = 0; rep < 2; ++rep)
      for (double xi : x) acc += std::sin(xi) * std::cos(xi);
    const double ns = std::chrono::duration<double, std::nano>(clk::now() - t0).count();
    g_sink = g_sink + acc;
    best = std::min(best, ns / (2.0 * x.size()));
  }
  return best;
}

}  // namespace

extern "C" __attribute__((noinline)) void fulcrum_floor_loop(int algo_index, const Model& m, Data& d,
                                                              const std::vector<fb::State>& pool,
                                                              long calls) {
  const Algo algo = static_cast<Algo>(algo_index);
  for (long c = 0; c < calls; ++c) {
    const fb::State& s = pool[static_cast<std::size_t>(c) & (fb::kPoolSize - 1)];
    switch (algo) {
      case Algo::FK: forwardKinematics(m, d, s.q, s.v); break;
      case Algo::FK_NOMOM: detail::forwardKinematicsWithoutMomentum(m, d, s.q, s.v); break;
      case Algo::CENTROIDAL: computeCentroidalMomentum(m, d, s.q, s.v); break;
      case Algo::RNEA: rnea(m, d, s.q, s.v, s.a); break;
      case Algo::RNEA_NOCOM: detail::rneaWithoutCentroidal(m, d, s.q, s.v, s.a); break;
      case Algo::CRBA: crba(m, d, s.q); break;
      case Algo::ABA: aba(m, d, s.q, s.v, s.tau); break;
    }
    asm volatile("" ::: "memory");
  }
}

int main(int argc, char** argv) {
  if (argc >= 2 && std::strcmp(argv[1], "clock") == 0) {
    std::printf("ghz %.4f\nsincos_ns %.3f\n", clockGHz(), sinCosNs());
    return 0;
  }
  Algo algo;
  if (argc < 5 || std::strcmp(argv[1], "run") != 0 || !parseAlgo(argv[3], algo)) {
    std::fprintf(stderr, "usage: %s clock | run URDF ALGO CALLS [--fixed]\n", argv[0]);
    return 2;
  }
  const bool fixed = argc > 5 && std::strcmp(argv[5], "--fixed") == 0;
  try {
    const Model m = robots::loadUrdfFile(argv[2], robots::UrdfOptions{!fixed}).model;
    Data d(m);
    const std::vector<fb::State> pool = fb::makeStatePool(m);
    const long calls = std::stol(argv[4]);
    Dl_info lib{}, self{};
    dladdr(reinterpret_cast<void*>(static_cast<void (*)(const Model&, Data&, const VecX&)>(&forwardKinematics)),
           &lib);
    dladdr(reinterpret_cast<void*>(&fulcrum_floor_loop), &self);
    std::printf("engine %s %p\nself %s %p\nnb %d\nnv %d\njoints %d\n", lib.dli_fname, lib.dli_fbase,
                self.dli_fname, self.dli_fbase, m.nb, m.nv, m.njoints);
    fulcrum_floor_loop(static_cast<int>(algo), m, d, pool, calls);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fulcrum_bench_floor: %s\n", e.what());
    return 1;
  }
  return 0;
}
