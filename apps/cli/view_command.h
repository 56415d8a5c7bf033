// `fulcrum view RUN [--out FILE.html] [--fps N] [--signals LIST] [--viewer-dir DIR]`:
// writes one self-contained HTML page that replays a run in 3D (three.js)
// with its signals plotted beside it (uPlot). RUN is a `fulcrum run` output
// folder or a .flog. The poses are the engine's forward kinematics of the
// logged q; the page's JavaScript libraries are inlined from viewer/node_modules
// (docs/viewer.md).
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "common.h"

namespace fulcrum::cli {

struct ViewOptions {
  std::string run;         // run folder or .flog
  std::string out;         // default: <folder of the log>/view.html
  double fps = 60.0;
  std::string signals;     // comma-separated signal names ("" : the default plots)
  std::string viewer_dir;  // default: $FULCRUM_VIEWER_DIR, else <data dir>/viewer
  bool quiet = false;
};

struct ViewResult {
  std::string path;        // the page written
  std::size_t bytes = 0;
  long frames = 0;
  std::vector<std::string> warnings;
};

// Builds and writes the page (atomically). Throws InputError / UsageError.
ViewResult writeView(const ViewOptions& opt);

class ViewCommand {
 public:
  explicit ViewCommand(CLI::App& app);
  bool parsed() const { return cmd_->parsed(); }
  int run() const;

 private:
  CLI::App* cmd_;
  ViewOptions opt_;
};

}  // namespace fulcrum::cli
