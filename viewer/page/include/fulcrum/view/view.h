// fulcrum::view: the replay page of a run (docs/viewer.md). One self-contained
// HTML file: the robot moving in 3D (three.js) with the recorded signals
// plotted beside it (uPlot). `fulcrum view` and the Python module's
// `fulcrum.view(run_dir, out_html)` are thin callers of writeView.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "fulcrum/io/log.h"
#include "fulcrum/scenario/scenario.h"

namespace fulcrum::view {

// A failure of writeView: one line that starts with the file it is about.
// Input: a bad file or content (the CLI's exit 1); Usage: a bad option value
// (the CLI's exit 2).
class ViewError : public std::runtime_error {
 public:
  enum class Kind { Input, Usage };
  ViewError(Kind kind, const std::string& what);
  Kind kind() const { return kind_; }

 private:
  Kind kind_;
};

struct ViewOptions {
  std::string run;         // a `fulcrum run` output folder, or a .flog
  std::string out;         // default: <folder of the log>/view.html
  double fps = 60.0;       // in (0, 1000]
  std::string signals;     // comma-separated signal names ("" : the default plots)
  std::string viewer_dir;  // default: defaultViewerDir()
  // The contact points' statuses: from a replay of the run (scenario::replayLog;
  // it costs the run's simulation time again), else, or when the run cannot be
  // replayed here, estimated from the logged counts with a warning.
  bool replay = true;
};

struct ViewResult {
  std::string path;        // the page written
  std::size_t bytes = 0;
  long frames = 0;
  std::vector<std::string> warnings;  // one line each
};

// Builds the page and writes it atomically (a failure leaves no page, and an
// existing one as it was). Throws ViewError.
ViewResult writeView(const ViewOptions& opt);

// The folder holding the page's src/ and node_modules/: $FULCRUM_VIEWER_DIR,
// else $FULCRUM_DATA_DIR/viewer, else share/fulcrum/viewer of the prefix this
// library is installed in (or of the build tree).
std::string defaultViewerDir();

// Meshes are decimated by vertex clustering on a grid of this many cells along
// the mesh's longest side (docs/viewer.md, "Meshes").
inline constexpr int kMeshGridCells = 128;

}  // namespace fulcrum::view
