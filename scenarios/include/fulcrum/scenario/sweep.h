// Sweeps (docs/sweeps.md): one base scenario, parameters varied by their key
// path in the scenario schema, every variant run on its own Runner.
//
// A sweep file (YAML) is parsed into a SweepSpec; variant i's parameter values
// are a pure function of the file and i, and so is its row of results.csv
// (everything but the wall time): the rows are the same for any number of
// threads, any completion order, and on any Dask worker.
//
// Errors are ScenarioErrors: one line, starting with the sweep file's name and
// naming the key, e.g.
//   backdrive_map.yaml: parameters[1].range.step: expected a number > 0, got 0
//   backdrive_map.yaml: ground.amplitude_degg (parameters[0]): unknown key ...
// No YAML or JSON library type crosses this header.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "fulcrum/scenario/scenario.h"

namespace fulcrum::scenario {

inline constexpr std::size_t kDefaultMaxVariants = 10000;

// One swept key: its values as YAML text (a scalar's text, or a flow-style
// list / mapping), in the order the variants take them.
struct SweepParameter {
  std::string key;                   // key path, e.g. pushes[0].impulse
  std::vector<std::string> values;
  std::vector<bool> scalar;          // per value: a scalar (else a list or a mapping)
};

// A sweep axis: parameters that vary together (a zip group, or one parameter).
struct SweepAxis {
  std::vector<std::size_t> params;   // indices into SweepSpec::params
  std::size_t size = 0;
};

struct SweepSpec {
  std::string path;                  // the sweep file (absolute; "" when parsed from text)
  std::string source;                // its name in messages
  std::string text;                  // the sweep file's text as read
  std::string base_text;             // the base scenario's YAML text
  std::string base_path;             // the base scenario file as the sweep resolves it ("" when inline)
  std::string base_source;           // the base scenario's name in messages
  std::string base_dir;              // where the base scenario's relative paths start
  std::string base_name;             // the variants' scenario name
  std::vector<std::pair<std::string, std::string>> set;  // fixed (key path, YAML value) for every variant
  std::vector<SweepParameter> params;  // the swept keys, in file order (results.csv's columns)
  std::vector<SweepAxis> axes;       // product of the axes; the last varies fastest
  std::vector<std::string> metrics;  // summary.json keys (results.csv's columns)
  std::size_t max_variants = kDefaultMaxVariants;
  std::size_t count = 0;             // the number of variants
  // In-memory inputs (the base scenario, the models), read before the
  // filesystem by the sweep and by every variant's Runner; null: none.
  std::shared_ptr<const InputFiles> files;
};

// Parses sweep YAML text (`source` names it in errors, `base_dir` is where the
// base scenario's path starts) or a file. Checks every parameter value against
// the scenario loader (with the other parameters at their first values)
// unless check_values is false (a Dask task of a sweep its client checked).
// `files`: in-memory inputs looked up before the filesystem (a sealed set:
// instead of it; sweepInputFiles makes one). Throws ScenarioError.
SweepSpec parseSweepText(const std::string& text, const std::string& source, const std::string& base_dir,
                         bool check_values = true, std::shared_ptr<const InputFiles> files = nullptr);
SweepSpec loadSweep(const std::string& path);
// Throws ScenarioError when spec.count > spec.max_variants (unless `yes`).
void checkVariantCount(const SweepSpec& spec, bool yes);

// FNV-1a of everything a row depends on: the sweep text, the base
// scenario's text and the bytes of every model file the variants load (the
// base's robot.urdf, and each value of a swept robot.urdf). `fulcrum sweep`
// stores it beside the results (DIR/results.inputs) and --resume refuses a
// mismatch. Each file is read from spec.files first. Throws ScenarioError
// when a model file cannot be read.
std::uint64_t sweepInputsHash(const SweepSpec& spec);
// DIR/results.inputs: "fulcrum sweep inputs 0x<sweepInputsHash>\n".
std::string sweepInputsRecord(const SweepSpec& spec);
// The model files the variants load, as sweepInputsHash takes them (variant
// 0's; every variant's when robot.urdf is swept or set), each once.
std::vector<std::string> sweepModelPaths(const SweepSpec& spec);
// Every file a row depends on, by content: the base scenario file (when the
// base is a file) and each of sweepModelPaths. Parsed with these files sealed,
// the sweep gives the same rows and the same sweepInputsHash without opening
// a file (a Dask task; docs/sweeps.md, "The inputs bundle"). Throws ScenarioError.
InputFiles sweepInputFiles(const SweepSpec& spec);

// Variant i's value index per parameter, and its scenario (the base with the
// set keys and the variant's values applied, then loaded). Throws ScenarioError.
std::vector<std::size_t> variantChoice(const SweepSpec& spec, std::size_t i);
ScenarioSpec variantScenario(const SweepSpec& spec, std::size_t i);

// One variant's result: results.csv's row (the fields before wall_time_s are a
// pure function of the sweep and the index).
struct SweepRow {
  std::size_t index = 0;
  std::vector<std::string> values;   // per parameter (YAML text)
  std::vector<std::string> metrics;  // per metric (JSON text: number, true/false, null, "string")
  std::string state_hash;            // "0x..." ("" when the variant did not run)
  std::string error;                 // "" or the one-line message (divergence, bad variant)
  double wall_time_s = 0.0;
  long steps = 0;                    // physics steps taken
};

// Runs variant i (its own Runner). Never throws for a bad variant: the error
// is in the row. `log_path` (optional): its log, replayable with fulcrum replay.
SweepRow runVariant(const SweepSpec& spec, std::size_t i, const std::string& log_path = "");

// Runs the variants `indices` on `jobs` threads (0: all cores), each variant
// on its own Runner; `done(row)` is called (on the calling thread, in the
// order of `indices`) as soon as the row and every row before it are ready.
// Returns the rows in the order of `indices`.
std::vector<SweepRow> runVariants(const SweepSpec& spec, const std::vector<std::size_t>& indices, unsigned jobs,
                                  const std::function<void(const SweepRow&)>& done = {},
                                  const std::string& log_dir = "");

// results.csv: the header line and a row's line (each with its '\n'). The
// columns: index, the parameters, the metrics, state_hash, error, wall_time_s
// (the only column that differs between runs: keep it out of comparisons).
std::string csvHeader(const SweepSpec& spec);
std::string csvLine(const SweepRow& row);
// The log file of variant i under `log_dir`: log_dir/variant_000012.flog.
std::string variantLogPath(const std::string& log_dir, std::size_t i);

}  // namespace fulcrum::scenario
