#include "view_command.h"

#include <iostream>

namespace fulcrum::cli {

view::ViewResult writePage(const view::ViewOptions& opt) {
  try {
    return view::writeView(opt);
  } catch (const view::ViewError& e) {
    if (e.kind() == view::ViewError::Kind::Usage) throw UsageError(e.what());
    throw InputError(e.what());
  }
}

ViewCommand::ViewCommand(CLI::App& app) {
  cmd_ = app.add_subcommand("view", "Write a self-contained HTML page that replays a run in 3D with its plots "
                                    "(docs/viewer.md).");
  cmd_->add_option("run", opt_.view.run, "A 'fulcrum run' output folder or a .flog")->required();
  cmd_->add_option("-o,--out", opt_.view.out, "The page to write (default: view.html beside the log)");
  cmd_->add_option("--fps", opt_.view.fps, "Frames per second of the replay (default 60)");
  cmd_->add_option("-s,--signals", opt_.view.signals,
                   "Comma-separated signals to plot (signals.csv columns, or log signals without it) instead of the "
                   "default plots");
  cmd_->add_option("--viewer-dir", opt_.view.viewer_dir,
                   "The viewer's folder (src/, node_modules/); default $FULCRUM_VIEWER_DIR, else the data folder's");
  cmd_->add_flag("-q,--quiet", opt_.quiet, "Print nothing on success");
}

int ViewCommand::run() const {
  const view::ViewResult r = writePage(opt_.view);
  for (const std::string& w : r.warnings) std::cerr << "fulcrum: warning: " << oneLine(w) << "\n";
  if (!opt_.quiet)
    std::cout << "wrote " << r.path << " (" << r.frames << " frames, " << r.bytes << " bytes)\n";
  return kExitOk;
}

}  // namespace fulcrum::cli
