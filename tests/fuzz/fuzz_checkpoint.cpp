// The checkpoint decoder, then Runner::restore into the scenario the seeds
// were taken in (assets/pendulum.yaml) and a few steps. Invariant: bytes
// either decode or throw LogError; a decoded checkpoint restores or throws
// ScenarioError, each with a one-line message; a restored state is finite and
// steps (Ok with a finite state, or Diverged with a message). The fuzz build
// skips the state-hash check after restore (FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <string>

#include "fulcrum/io/log.h"
#include "fulcrum/scenario/scenario.h"
#include "fuzz_common.h"

using namespace fulcrum;

namespace {
const scenario::ScenarioSpec& spec() {
  static const scenario::ScenarioSpec s = scenario::loadScenario("pendulum.yaml");
  return s;
}
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  if (chdir(fuzz::assetsDir().c_str()) != 0) fuzz::finding("cannot enter the assets folder " + fuzz::assetsDir());
  spec();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* bytes, std::size_t size) {
  const std::string b(reinterpret_cast<const char*>(bytes), size);
  io::Checkpoint ck;
  try {
    ck = io::decodeCheckpoint(b, "fuzz.ckpt");
  } catch (const io::LogError& e) {
    fuzz::checkMessage("decodeCheckpoint", e.what());
    return 0;
  }
  scenario::Runner runner(spec());
  try {
    runner.restore(ck, "fuzz.ckpt");
  } catch (const scenario::ScenarioError& e) {
    fuzz::checkMessage("restore", e.what());
    return 0;
  }
  const sim::SimState& s = runner.world().state();
  if (!s.q.allFinite() || !s.v.allFinite()) fuzz::finding("restore accepted a non-finite state");
  for (int i = 0; i < 10 && runner.stepCount() < runner.plannedSteps(); ++i) {
    if (runner.step() != sim::StepStatus::Ok) {
      fuzz::checkMessage("step", runner.lastError());
      return 0;
    }
    if (!s.q.allFinite() || !s.v.allFinite()) fuzz::finding("a step returned Ok with a non-finite state");
  }
  return 0;
}
