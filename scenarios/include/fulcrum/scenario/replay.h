// Replaying a log (docs/logs.md, "Replay"): the one driver behind `fulcrum
// replay`, `fulcrum view`'s contact statuses and embedders that re-simulate a
// recorded run.
//
// The runner comes from the log's header (makeReplayRunner). replayLog checks
// that the log belongs to it (model hash, start step, record layout, finite
// recorded inputs), restores the start checkpoint of a resumed run, then steps
// it with the recorded external wrenches and compares every step's record with
// the log's, word for word. A log that cannot be replayed is a ScenarioError
// (io::LogError for a corrupt start checkpoint), one line naming the log; a
// replay that differs is a result, not an error.
#pragma once

#include <functional>
#include <string>

#include "fulcrum/io/log.h"
#include "fulcrum/scenario/scenario.h"

namespace fulcrum::scenario {

struct ReplayResult {
  enum class Outcome {
    Identical,  // every record matched (and a recorded divergence was reproduced)
    Differs,    // a step differs from the log: `step`, `t`, `what`
    Stopped,    // the callback stopped the replay after record `steps - 1`
  };
  Outcome outcome = Outcome::Identical;
  long steps = 0;                      // records replayed and matched
  bool diverged_as_recorded = false;   // Identical, and the log's run ended on this divergence
  long step = 0;                       // Differs: the step that differs
  double t = 0.0;                      // its time
  // Differs: one line, e.g. "q[joint 'knee'] 0x3fb9... != 0x3fb9... (log 0.1, replay 0.1000000001)",
  // "the replay diverged (...), the log did not".
  std::string what;
};

// Called after each matching step with the record index i (the world is at
// step log.firstStep() + i); returning false stops the replay there.
using ReplayStep = std::function<bool(long record)>;

// `run` must be freshly made from `log`'s header (makeReplayRunner): its world
// at the scenario's first step. Throws as described above.
ReplayResult replayLog(Runner& run, const io::LogReader& log, const ReplayStep& on_step = {});

}  // namespace fulcrum::scenario
