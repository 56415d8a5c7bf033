// `fulcrum sweep SWEEP.yaml --out DIR [--jobs N] [--resume] [--logs] [--yes]`:
// runs every variant of a sweep file (docs/sweeps.md) on a thread pool and
// writes DIR/results.csv, one row per variant in index order. The rows (but
// the wall time) do not depend on --jobs. While it runs the rows go to
// DIR/results.csv.partial, one complete line at a time; at the end that file
// is renamed results.csv. --resume continues a partial file.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

namespace fulcrum::cli {

class SweepCommand {
 public:
  explicit SweepCommand(CLI::App& app);
  bool parsed() const { return cmd_->parsed(); }
  int run() const;

 private:
  CLI::App* cmd_;
  std::string sweep_, out_;
  unsigned jobs_ = 0;
  bool resume_ = false, logs_ = false, yes_ = false, quiet_ = false;
};

}  // namespace fulcrum::cli
