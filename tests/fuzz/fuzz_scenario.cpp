// The YAML scenario loader, then the runner for a few steps. Invariant: text
// either parses and builds a runner, or throws ScenarioError with a one-line
// message; a runner steps (Ok or a Diverged status with a message), with a
// finite state after every Ok step.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "fulcrum/scenario/scenario.h"
#include "fuzz_common.h"

using namespace fulcrum;

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  if (chdir(fuzz::assetsDir().c_str()) != 0) fuzz::finding("cannot enter the assets folder " + fuzz::assetsDir());
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* bytes, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(bytes), size);
  std::unique_ptr<scenario::Runner> runner;
  try {
    const scenario::ScenarioSpec spec = scenario::parseScenarioText(text, "fuzz.yaml", ".");
    runner = std::make_unique<scenario::Runner>(spec);
  } catch (const scenario::ScenarioError& e) {
    fuzz::checkMessage("scenario", e.what());
    return 0;
  }
  // A few steps: enough to reach the controllers, the ground and the events
  // of step 1, bounded so that a long scenario does not slow the fuzzer.
  const long steps = runner->plannedSteps() < 20 ? runner->plannedSteps() : 20;
  for (long i = 0; i < steps; ++i) {
    if (runner->step() != sim::StepStatus::Ok) {
      fuzz::checkMessage("step", runner->lastError());
      return 0;
    }
    const sim::SimState& s = runner->world().state();
    if (!s.q.allFinite() || !s.v.allFinite()) fuzz::finding("a step returned Ok with a non-finite state");
  }
  return 0;
}
