#include "view_command.h"

#include <cstdint>
#include <cstring>
#include <iostream>

#include "fulcrum/io/log.h"
#include "fulcrum/scenario/scenario.h"
#include "fulcrum/view/view.h"

namespace fulcrum::cli {

namespace {

using sim::LogReader;

// Each contact point's status at the frames' records, by re-simulating the run
// as `fulcrum replay` does (the recorded external wrenches fed back, every
// step's q compared bit for bit with the log's; a resumed run from its start
// checkpoint). Empty, with the reason in `why`, when the run cannot be
// replayed here (this build's steps differ from the log's, say).
std::vector<std::uint8_t> replayContactStatus(scenario::Runner& run, const LogReader& log, const std::vector<long>& rec,
                                              std::string& why) {
  sim::World& world = run.world();
  const Model& model = world.model();
  const sim::LogLayout& layout = log.layout();
  const std::string start_hex = log.headerString("start_checkpoint");
  if (!start_hex.empty()) {  // a resumed run starts from its checkpoint
    const std::string src = log.path() + " (start checkpoint)";
    try {
      run.restore(sim::decodeCheckpoint(sim::fromHex(start_hex), src), src);
    } catch (const std::exception& e) {
      why = "its start checkpoint cannot be restored: " + oneLine(e.what());
      return {};
    }
  }
  if (world.state().step != log.firstStep() - 1) {
    why = "the log does not start at the scenario's first step";
    return {};
  }
  std::vector<int> ext_field;
  for (const std::string& name : run.externalNames()) {
    ext_field.push_back(layout.index("ext." + name + ".tx"));
    if (ext_field.back() < 0) {
      why = "the log has no ext." + name + " fields";
      return {};
    }
  }
  std::vector<Force> ext(ext_field.size(), Force::Zero());
  const std::size_t np = static_cast<std::size_t>(world.contact().numPoints());
  std::vector<std::uint8_t> out;
  out.reserve(rec.size() * np);
  std::size_t next = 0;  // the next frame to fill
  for (long i = 0; i <= rec.back(); ++i) {
    for (std::size_t e = 0; e < ext_field.size(); ++e)
      for (int c = 0; c < 6; ++c) ext[e].m[c] = log.f64(i, ext_field[e] + c);
    if (run.step(ext) != sim::StepStatus::Ok) {
      why = "the replay diverged at step " + std::to_string(log.firstStep() + i) + ", the log did not";
      return {};
    }
    const VecX& q = world.state().q;
    for (int j = 0; j < model.nq; ++j) {
      if (std::memcmp(&q[j], log.record(i) + 8 * (2 + j), 8) != 0) {
        why = "this build's replay differs from the log at step " + std::to_string(log.firstStep() + i);
        return {};
      }
    }
    for (; next < rec.size() && rec[next] == i; ++next)
      for (const sim::ContactPointState& p : world.state().contact) out.push_back(static_cast<std::uint8_t>(p.status));
  }
  return out;
}

}  // namespace

ViewResult writeView(const ViewOptions& opt) {
  view::ViewOptions v;
  v.run = opt.run;
  v.out = opt.out;
  v.fps = opt.fps;
  v.signals = opt.signals;
  v.viewer_dir = opt.viewer_dir;
  v.contact_status = replayContactStatus;
  try {
    const view::ViewResult r = view::writeView(v);
    return {r.path, r.bytes, r.frames, r.warnings};
  } catch (const view::ViewError& e) {
    if (e.kind() == view::ViewError::Kind::Usage) throw UsageError(e.what());
    throw InputError(e.what());
  }
}

ViewCommand::ViewCommand(CLI::App& app) {
  cmd_ = app.add_subcommand("view", "Write a self-contained HTML page that replays a run in 3D with its plots "
                                    "(docs/viewer.md).");
  cmd_->add_option("run", opt_.run, "A 'fulcrum run' output folder or a .flog")->required();
  cmd_->add_option("-o,--out", opt_.out, "The page to write (default: view.html beside the log)");
  cmd_->add_option("--fps", opt_.fps, "Frames per second of the replay (default 60)");
  cmd_->add_option("-s,--signals", opt_.signals,
                   "Comma-separated signals to plot (signals.csv columns, or log signals without it) instead of the "
                   "default plots");
  cmd_->add_option("--viewer-dir", opt_.viewer_dir,
                   "The viewer's folder (src/, node_modules/); default $FULCRUM_VIEWER_DIR, else the data folder's");
  cmd_->add_flag("-q,--quiet", opt_.quiet, "Print nothing on success");
}

int ViewCommand::run() const {
  const ViewResult r = writeView(opt_);
  for (const std::string& w : r.warnings) std::cerr << "fulcrum: warning: " << oneLine(w) << "\n";
  if (!opt_.quiet)
    std::cout << "wrote " << r.path << " (" << r.frames << " frames, " << r.bytes << " bytes)\n";
  return kExitOk;
}

}  // namespace fulcrum::cli
