// The three layers of a step of the humanoid kick (scenarios/humanoid_kick.yaml:
// the 26-DOF humanoid on its right leg, 2 soles of 2 x 2 points, servos on
// every joint, F/T sensors, the 3D balance controller and the minimum-jerk
// keyframes), ns per call, from the state after 1 s of the scenario:
//   KICK_ABA            aba(model, data, q, v, tau) at that state (tau: the
//                       last applied joint torques; no external wrenches)
//   KICK_WORLD_STEP     sim::World::step() of the World the scenario's Runner
//                       built (contact, servos, sensors, integration), its
//                       controller detached: the commands stay as they were
//   KICK_RUNNER_STEP    Runner::step(): the World step with the scenario's
//                       controller (balance + motion on every control tick)
//   KICK_SCENARIO_STEP  one step of `fulcrum run`: Runner::stepObserved() with
//                       runScenario's observers (tick kinematics, signals.csv
//                       and sticks.csv in memory, metrics, the log written to a
//                       temporary file)
// The state after 1 s is restored every 2048 steps (0.5 s, outside the timing).
// At the end the ratios of the means are printed:
//   world_over_aba = KICK_WORLD_STEP / KICK_ABA, runner_over_aba, scenario_over_aba.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "fulcrum/engine/engine.h"
#include "fulcrum/scenario/scenario.h"
#include "fulcrum/sim/world.h"

using namespace fulcrum;

namespace {

constexpr long kSettleSteps = 4000;   // 1 s at dt = 0.25 ms
constexpr long kRestoreEvery = 2048;  // steps between restores of the settled state

struct Kick {
  std::unique_ptr<scenario::Runner> runner;
  std::unique_ptr<scenario::RunOutputs> outputs;
  std::string log_path;
  sim::SimState settled;
  std::unique_ptr<Data> data;
  VecX q, v, tau;
};

void stepOk(sim::StepStatus s, const scenario::Runner& r) {
  if (s != sim::StepStatus::Ok) {
    std::fprintf(stderr, "bench_layers: the kick diverged at step %ld: %s\n", r.stepCount(), r.lastError().c_str());
    std::exit(1);
  }
}

// Times `step` (one step of the kick), restoring the settled state outside the
// timing every kRestoreEvery steps so the robot keeps kicking from the same place.
template <class Restore, class Step>
void timeSteps(benchmark::State& st, const scenario::Runner& r, const Restore& restore, const Step& step) {
  restore();
  long n = 0;
  for (auto _ : st) {
    stepOk(step(), r);
    if (++n == kRestoreEvery) {
      st.PauseTiming();
      restore();
      n = 0;
      st.ResumeTiming();
    }
  }
  restore();
}

// Means (ns) of the benchmarks by name; the mean aggregate when repeated.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (r.error_occurred) continue;
      const std::string name = r.run_name.function_name;
      if (r.run_type == Run::RT_Aggregate) {
        if (r.aggregate_name == "mean") mean[name] = r.GetAdjustedRealTime();
      } else if (!mean.count(name) || r.repetitions <= 1) {
        mean[name] = r.GetAdjustedRealTime();
      }
    }
    ConsoleReporter::ReportRuns(runs);
  }
  std::map<std::string, double> mean;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;

  Kick k;
  const std::string yaml = std::string(FULCRUM_SOURCE_DIR) + "/scenarios/humanoid_kick.yaml";
  const scenario::ScenarioSpec spec = scenario::loadScenario(yaml);
  k.runner = std::make_unique<scenario::Runner>(spec);
  scenario::Runner& r = *k.runner;
  k.log_path = (std::filesystem::temp_directory_path() / ("fulcrum_bench_layers_" + std::to_string(::getpid()) + ".flog")).string();
  // signals.csv and sticks.csv stream into a scratch folder (never committed:
  // their .tmp files go with the outputs).
  const std::string csv_dir = k.log_path + ".d";
  std::filesystem::create_directories(csv_dir);
  k.outputs = std::make_unique<scenario::RunOutputs>(r, k.log_path, "", csv_dir);
  const std::vector<scenario::RunObserver*>& obs = k.outputs->observers();
  for (scenario::RunObserver* o : obs) o->onStart(r);
  for (long i = 0; i < kSettleSteps; ++i) stepOk(r.stepObserved(obs), r);
  k.settled = r.world().save();
  const Model& m = r.world().model();
  k.q = k.settled.q;
  k.v = k.settled.v;
  k.tau = r.world().jointTorques();
  k.data = std::make_unique<Data>(m);
  int touching = 0;
  for (const sim::SoleWrench& w : r.world().soleWrenches()) touching += w.points_in_contact;
  std::fprintf(stderr, "bench_layers: humanoid_kick at t = %.3f s: nq=%d nv=%d, %zu actuators, %d contact points (%d touching)\n",
               r.world().state().t, m.nq, m.nv, r.world().actuators().size(), r.world().contact().numPoints(), touching);

  auto restore = [&k]() { k.runner->world().restore(k.settled); };

  benchmark::RegisterBenchmark("KICK_ABA", [&k, &m](benchmark::State& st) {
    for (auto _ : st) {
      benchmark::DoNotOptimize(aba(m, *k.data, k.q, k.v, k.tau).data());
      benchmark::ClobberMemory();
    }
    st.counters["nv"] = m.nv;
  })->Unit(benchmark::kNanosecond);

  benchmark::RegisterBenchmark("KICK_WORLD_STEP", [&k, restore](benchmark::State& st) {
    scenario::Runner& r = *k.runner;
    r.setExternalControl(true);  // the World alone: the commands stay where the controller left them
    timeSteps(st, r, restore, [&r] { return r.world().step(); });
    r.setExternalControl(false);
  })->Unit(benchmark::kNanosecond);

  benchmark::RegisterBenchmark("KICK_RUNNER_STEP", [&k, restore](benchmark::State& st) {
    scenario::Runner& r = *k.runner;
    timeSteps(st, r, restore, [&r] { return r.step(); });
  })->Unit(benchmark::kNanosecond);

  benchmark::RegisterBenchmark("KICK_SCENARIO_STEP", [&k, &obs, restore](benchmark::State& st) {
    scenario::Runner& r = *k.runner;
    timeSteps(st, r, restore, [&r, &obs] { return r.stepObserved(obs); });
  })->Unit(benchmark::kNanosecond);

  benchmark::AddCustomContext("fulcrum_scenario", yaml);
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  for (scenario::RunObserver* o : obs) o->onFinish(r, "");
  k.outputs.reset();
  std::error_code ec;
  std::filesystem::remove(k.log_path, ec);
  std::filesystem::remove_all(csv_dir, ec);

  const auto at = [&](const char* n) {
    const auto it = reporter.mean.find(n);
    return it == reporter.mean.end() ? 0.0 : it->second;
  };
  const double aba_ns = at("KICK_ABA");
  if (aba_ns > 0) {
    std::printf("\n");
    for (const auto& [name, key] : {std::pair{"KICK_WORLD_STEP", "world_over_aba"}, std::pair{"KICK_RUNNER_STEP", "runner_over_aba"},
                                    std::pair{"KICK_SCENARIO_STEP", "scenario_over_aba"}})
      if (at(name) > 0) std::printf("%-18s %6.2f   (%s %.0f ns / KICK_ABA %.0f ns)\n", key, at(name) / aba_ns, name, at(name), aba_ns);
  }
  benchmark::Shutdown();
  return 0;
}
