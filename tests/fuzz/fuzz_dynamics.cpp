// The input of `fulcrum dynamics` (JSON states) against the bundled humanoid
// (floating base) or the test pendulum tests/data/cli/pendulum.urdf (fixed base), chosen by the first byte.
// Invariant: text parses into states within the documented bounds or throws
// InputError with a one-line message; the dynamics of a parsed state are
// finite (the models are regular, the bounds keep every number moderate).
#include <cstddef>
#include <cstdint>
#include <string>

#include "../../apps/cli/common.h"
#include "../../apps/cli/evaluate.h"
#include "../../apps/cli/states.h"
#include "fulcrum/robots/urdf_loader.h"
#include "fuzz_common.h"

using namespace fulcrum;

namespace {
const Model& humanoid() {
  static const Model m =
      robots::loadUrdfFile(std::string(FULCRUM_SOURCE_DIR) + "/robots/models/humanoid26.urdf", {true}).model;
  return m;
}
const Model& pendulum() {
  static const Model m =
      robots::loadUrdfFile(std::string(FULCRUM_SOURCE_DIR) + "/tests/data/cli/pendulum.urdf", {false}).model;
  return m;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* bytes, std::size_t size) {
  if (size < 1) return 0;
  Model model = (bytes[0] & 1) ? humanoid() : pendulum();
  const std::string text(reinterpret_cast<const char*>(bytes) + 1, size - 1);
  cli::DynamicsInput in;
  try {
    in = cli::parseDynamicsInput(text, "fuzz.json", model);
  } catch (const cli::InputError& e) {
    fuzz::checkMessage("parseDynamicsInput", e.what());
    return 0;
  }
  model.gravity = in.gravity;
  Data data(model);
  for (const cli::State& s : in.samples) {
    const cli::SampleResult r = cli::evaluate(model, data, s);
    if (!cli::allFinite(r)) fuzz::finding("the dynamics of a parsed state are not finite");
  }
  return 0;
}
