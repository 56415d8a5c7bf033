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
#include "fulcrum/view/view.h"

namespace fulcrum::cli {

struct ViewCommandOptions {
  view::ViewOptions view;  // the page (fulcrum/view/view.h)
  bool quiet = false;
};

// view::writeView, its errors as the CLI's: throws InputError / UsageError.
view::ViewResult writePage(const view::ViewOptions& opt);

class ViewCommand {
 public:
  explicit ViewCommand(CLI::App& app);
  bool parsed() const { return cmd_->parsed(); }
  int run() const;

 private:
  CLI::App* cmd_;
  ViewCommandOptions opt_;
};

}  // namespace fulcrum::cli
