// `fulcrum run SCENARIO.yaml [--out DIR] [--quiet] [--duration S] [--figures]
//              [--checkpoint-at K --checkpoint FILE] [--resume FILE] [inertia flags]`:
// runs a YAML scenario (docs/scenarios.md) and writes DIR/run.flog,
// signals.csv, sticks.csv and summary.json; with --figures also the PNG
// figures of scripts/plot_run.py; a checkpoint after step K; or starts from a
// checkpoint; with --view also DIR/view.html (fulcrum view, docs/viewer.md).
// A run that diverges writes its outputs and exits 1.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "common.h"

namespace fulcrum::cli {

class RunCommand {
 public:
  explicit RunCommand(CLI::App& app);
  bool parsed() const { return cmd_->parsed(); }
  int run() const;

 private:
  CLI::App* cmd_;
  std::string scenario_, out_;
  bool quiet_ = false, figures_ = false, view_ = false;
  double duration_ = 0.0;
  long checkpoint_at_ = -1;
  std::string checkpoint_, resume_;
  ModelLoadOptions load_;
};

}  // namespace fulcrum::cli
