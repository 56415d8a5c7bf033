// The cost of collision geometry in World::step() (docs/contact.md, "Collision
// geometry"): one floating 10 kg slab carrying N spheres (r = 2 cm) in a grid
// on its underside, N = 0, 10, 50, 200.
//   STEP_TOUCHING/N   resting on the ground: every sphere in contact (settled
//                     for 0.5 s first; the settled state is restored every 4096
//                     steps, outside the timing)
//   STEP_CLEAR/N      the same slab 1 m above the ground: the broad phase skips
//                     every sphere (the state is restored every 1024 steps,
//                     outside the timing: it falls 0.32 m at most)
// Semi-implicit Euler, dt = 0.25 ms, no actuators. ns per step.
#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "fulcrum/engine/engine.h"
#include "fulcrum/sim/world.h"

using namespace fulcrum;

namespace {

constexpr double kMass = 10.0, kRadius = 0.02, kSide = 0.4, kThick = 0.05;

std::unique_ptr<sim::World> slab(int n) {
  ModelBuilder b("slab");
  const double Ixx = kMass * (kSide * kSide + kThick * kThick) / 12.0;
  b.addRoot("slab", Inertia(kMass, Vec3::Zero(), Vec3(Ixx, Ixx, kMass * kSide * kSide / 6.0).asDiagonal()), true);
  Model model = b.build();
  std::vector<sim::GeometrySpec> geometries;
  // A full rows x cols grid (10 = 2 x 5, 50 = 5 x 10, 200 = 10 x 20), so the
  // slab rests level on every sphere.
  int rows = static_cast<int>(std::floor(std::sqrt(static_cast<double>(n))));
  while (rows > 1 && n % rows != 0) --rows;
  const int cols = n > 0 ? n / std::max(rows, 1) : 0;
  for (int i = 0; i < n; ++i) {
    sim::GeometrySpec g;
    g.name = "ball" + std::to_string(i);
    g.frame = "slab";
    g.kind = sim::GeometryKind::Sphere;
    g.radius = kRadius;
    const double x = kSide * ((i % cols + 0.5) / cols - 0.5), y = kSide * ((i / cols + 0.5) / rows - 0.5);
    g.placement = Transform(Mat3::Identity(), Vec3(x, y, -0.5 * kThick));
    geometries.push_back(g);
  }
  sim::WorldConfig cfg;
  cfg.dt = 2.5e-4;
  auto w = std::make_unique<sim::World>(std::move(model), std::make_shared<sim::StaticGround>(),
                                        std::vector<sim::SoleSpec>{}, std::vector<sim::ActuatorSpec>{}, cfg,
                                        std::vector<std::string>{}, std::move(geometries));
  return w;
}

VecX standing(const sim::World& w, double height) {
  VecX q = w.model().neutral();
  q[2] = height;
  return q;
}

void STEP_TOUCHING(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  auto w = slab(n);
  // Without geometry nothing holds the slab: it falls freely (the same step minus contact).
  w->reset(standing(*w, 0.5 * kThick + kRadius), VecX::Zero(w->model().nv));
  for (int i = 0; i < 2000; ++i)
    if (w->step() != sim::StepStatus::Ok) st.SkipWithError(w->lastError().c_str());
  const sim::SimState settled = w->save();
  int touching = 0;
  for (std::size_t g = 0; g < w->contact().geometries().size(); ++g) touching += w->geometryTouch(static_cast<int>(g)).slots;
  long k = 0;
  for (auto _ : st) {
    if (w->step() != sim::StepStatus::Ok) st.SkipWithError(w->lastError().c_str());
    if (++k % 4096 == 0) {
      st.PauseTiming();
      w->restore(settled);
      st.ResumeTiming();
    }
  }
  st.counters["touching"] = touching;
}

void STEP_CLEAR(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  auto w = slab(n);
  w->reset(standing(*w, 1.0), VecX::Zero(w->model().nv));
  const sim::SimState high = w->save();
  long k = 0;
  for (auto _ : st) {
    if (w->step() != sim::StepStatus::Ok) st.SkipWithError(w->lastError().c_str());
    if (++k % 1024 == 0) {
      st.PauseTiming();
      w->restore(high);
      st.ResumeTiming();
    }
  }
}

}  // namespace

BENCHMARK(STEP_TOUCHING)->Arg(0)->Arg(10)->Arg(50)->Arg(200);
BENCHMARK(STEP_CLEAR)->Arg(0)->Arg(10)->Arg(50)->Arg(200);
BENCHMARK_MAIN();
