#include "fulcrum/scenario/replay.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <vector>

namespace fulcrum::scenario {

namespace {

std::string bitsText(std::uint64_t bits, io::FieldType type) {
  switch (type) {
    case io::FieldType::F64: {
      double d;
      std::memcpy(&d, &bits, 8);
      return io::shortest(d);
    }
    case io::FieldType::I64: return std::to_string(static_cast<std::int64_t>(bits));
    case io::FieldType::U64: return std::to_string(bits);
  }
  return "";
}

std::uint64_t wordAt(const unsigned char* rec, std::size_t i) {
  std::uint64_t x;
  std::memcpy(&x, rec + 8 * i, 8);
  return x;
}

// The checks before the first step: the log belongs to this runner.
void checkLogMatchesRunner(Runner& run, const io::LogReader& log, const io::LogLayout& layout) {
  sim::World& world = run.world();
  if (run.modelHash() != log.modelHash()) {
    const std::string numbers = io::hex64(io::modelHash(world.model()));
    const std::string why = log.headerString("model_numbers_hash") == numbers
                                ? "; the URDF text changed, not the model's numbers"
                                : "; the model's numbers changed";
    throw ScenarioError(log.path() + ": model hash mismatch: the log was recorded with " + io::hex64(log.modelHash()) +
                        ", " + run.spec().model_path + " now gives " + io::hex64(run.modelHash()) + why);
  }
  const std::string start_hex = log.headerString("start_checkpoint");
  if (!start_hex.empty()) {  // a resumed run starts from its checkpoint
    std::string bytes;
    try {
      bytes = io::fromHex(start_hex);
    } catch (const std::invalid_argument& e) {
      throw ScenarioError(log.path() + ": corrupt header: start_checkpoint: " + e.what());
    }
    const std::string src = log.path() + " (start checkpoint)";
    run.restore(io::decodeCheckpoint(bytes, src), src);
  }
  if (world.state().step != log.firstStep() - 1)
    throw ScenarioError(log.path() + ": the log starts at step " + std::to_string(log.firstStep()) +
                        ", the replay at " + std::to_string(world.state().step + 1));
  if (!layout.sameNamesAndTypes(log.layout())) {
    std::size_t i = 0;
    const auto& a = log.layout().fields();
    const auto& b = layout.fields();
    while (i < a.size() && i < b.size() && a[i].name == b[i].name && a[i].type == b[i].type) ++i;
    throw ScenarioError(log.path() + ": the record layout differs from what this build writes for the scenario (field " +
                        std::to_string(i) + ": '" + (i < a.size() ? a[i].name : "(end)") + "' in the log, '" +
                        (i < b.size() ? b[i].name : "(end)") + "' here)");
  }
}

}  // namespace

ReplayResult replayLog(Runner& run, const io::LogReader& log, const ReplayStep& on_step) {
  sim::World& world = run.world();
  const io::LogLayout layout = io::LogLayout::forWorld(world, run.externalBodies(), run.externalNames());
  checkLogMatchesRunner(run, log, layout);

  // Where the recorded external inputs are. A run only ever applies finite
  // wrenches: every record is checked before the first step, so a corrupt
  // input is reported as such, not as the divergence it would cause.
  std::vector<int> ext_field;
  for (const std::string& n : run.externalNames()) ext_field.push_back(layout.index("ext." + n + ".tx"));
  for (long i = 0; i < log.numRecords(); ++i)
    for (int f : ext_field)
      for (int c = 0; c < 6; ++c) {
        const double x = log.f64(i, f + c);
        if (!std::isfinite(x))
          throw ScenarioError(log.path() + ": corrupt record " + std::to_string(i) + " (step " +
                              std::to_string(log.firstStep() + i) + "): " +
                              layout.fields()[static_cast<std::size_t>(f + c)].name + " = " + io::shortest(x) +
                              " is not finite");
      }

  ReplayResult r;
  std::vector<Force> ext(ext_field.size(), Force::Zero());
  std::vector<unsigned char> rec(layout.recordBytes());
  for (long i = 0; i < log.numRecords(); ++i) {
    const long step = log.firstStep() + i;
    for (std::size_t e = 0; e < ext_field.size(); ++e)
      for (int c = 0; c < 6; ++c) ext[e].m[c] = log.f64(i, ext_field[e] + c);
    if (run.step(ext) != sim::StepStatus::Ok) {
      r.outcome = ReplayResult::Outcome::Differs;
      r.step = step;
      r.t = world.state().t + world.config().dt;
      r.what = "the replay diverged (" + io::oneLine(run.lastError()) + "), the log did not";
      return r;
    }
    layout.fill(world, ext, rec.data());
    const unsigned char* logged = log.record(i);
    for (std::size_t f = 0; f < layout.size(); ++f) {
      const std::uint64_t a = wordAt(logged, f), b = wordAt(rec.data(), f);
      if (a == b) continue;
      const io::LogField& fd = layout.fields()[f];
      r.outcome = ReplayResult::Outcome::Differs;
      r.step = step;
      r.t = world.state().t;
      r.what = fd.label + " " + io::hex64(a) + " != " + io::hex64(b) + " (log " + bitsText(a, fd.type) + ", replay " +
               bitsText(b, fd.type) + ")";
      return r;
    }
    r.steps = i + 1;
    if (on_step && !on_step(i)) {
      r.outcome = ReplayResult::Outcome::Stopped;
      return r;
    }
  }
  if (!log.completed()) {
    // The run stopped on a divergence: the next step must diverge the same way
    // (its external input is the scenario's script: it was never recorded).
    const long step = log.firstStep() + log.numRecords();
    const double t = static_cast<double>(step) * world.config().dt;
    const std::string replayed = run.step() == sim::StepStatus::Ok ? std::string() : run.lastError();
    if (replayed != log.error()) {
      r.outcome = ReplayResult::Outcome::Differs;
      r.step = step;
      r.t = t;
      r.what = replayed.empty() ? "the log records a divergence (" + io::oneLine(log.error()) +
                                      "), the replay did not diverge"
                                : "the log records the divergence '" + io::oneLine(log.error()) + "', the replay '" +
                                      io::oneLine(replayed) + "'";
      return r;
    }
    r.diverged_as_recorded = true;
  }
  return r;
}

}  // namespace fulcrum::scenario
