// writeView (fulcrum/view/view.h) as its steps: where the run is, the page's
// files, the log and the world rebuilt from it, the frames, the run's other
// files (checked against the log), the data object, the template.
#include <dlfcn.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <memory>

#include "fulcrum/engine/centroidal.h"
#include "fulcrum/engine/kinematics.h"
#include "fulcrum/scenario/replay.h"
#include "parts.h"

namespace fulcrum::view {

using namespace detail;

namespace {

constexpr long kMaxFrames = 200000;

// ---- where things are ----

struct RunPaths {
  fs::path log, folder;
  std::string out;
};

RunPaths locateRun(const ViewOptions& opt) {
  std::error_code ec;
  RunPaths p;
  if (opt.run.empty()) inputError("(empty path): no run folder or log given");
  if (fs::is_directory(opt.run, ec)) {
    p.folder = opt.run;
    p.log = p.folder / "run.flog";
    if (!fs::exists(p.log, ec)) inputError(opt.run + ": no run.flog in this folder (give a 'fulcrum run' output folder or a .flog)");
  } else {
    if (!fs::exists(opt.run, ec)) inputError(opt.run + ": cannot open log: no such file or folder");
    p.log = opt.run;
    p.folder = p.log.parent_path();
    if (p.folder.empty()) p.folder = ".";
  }
  p.out = opt.out.empty() ? (p.folder / "view.html").string() : opt.out;
  return p;
}

// ---- the page's files ----

std::string viewerFile(const std::string& dir, const std::string& rel) {
  const std::string p = (fs::path(dir) / rel).string();
  std::error_code ec;
  if (!fs::is_regular_file(p, ec))
    inputError(p + ": missing: the viewer's files are not there (run 'npm ci' in viewer/, as scripts/setup.sh does; "
                   "or give --viewer-dir DIR or FULCRUM_VIEWER_DIR, a folder with src/ and node_modules/)");
  return readText(p, "viewer file");
}

struct ViewerFiles {
  std::string template_path, page, modules, style;
};

ViewerFiles loadViewerFiles(const std::string& vdir) {
  ViewerFiles v;
  v.template_path = (fs::path(vdir) / "src/index.html").string();
  v.page = viewerFile(vdir, "src/index.html");
  const std::vector<std::pair<std::string, std::string>> modules = {
      {"three/core", "node_modules/three/build/three.core.js"},
      {"three", "node_modules/three/build/three.module.js"},
      {"three/addons/controls/OrbitControls.js", "node_modules/three/examples/jsm/controls/OrbitControls.js"},
      {"uplot", "node_modules/uplot/dist/uPlot.esm.js"},
      {"@fulcrum/scene.js", "src/scene.js"},
      {"@fulcrum/plots.js", "src/plots.js"},
      {"@fulcrum/viewer.js", "src/viewer.js"},
  };
  for (const auto& [name, rel] : modules)
    v.modules += "<script type=\"text/plain\" data-module=\"" + name + "\">\n" + scriptSafe(viewerFile(vdir, rel)) + "\n</script>\n";
  v.style = viewerFile(vdir, "node_modules/uplot/dist/uPlot.min.css") + "\n" + viewerFile(vdir, "src/viewer.css");
  return v;
}

// ---- the log and its world ----

struct OpenRun {
  std::unique_ptr<io::LogReader> log;
  std::unique_ptr<scenario::Runner> runner;
  std::vector<std::string> warnings;  // the model loader's
};

OpenRun openRun(const std::string& log_path) {
  OpenRun r;
  try {
    r.log = std::make_unique<io::LogReader>(log_path);
  } catch (const io::LogError& e) {
    inputError(e.what());
  }
  if (r.log->numRecords() < 1) inputError(log_path + ": the log has no records");
  try {
    r.runner = scenario::makeReplayRunner(r.log->header(), log_path);
  } catch (const scenario::ScenarioError& e) {
    inputError(e.what());
  }
  r.warnings = r.runner->modelWarnings();
  const std::string& model_path = r.runner->spec().model_path;
  if (r.runner->modelHash() != r.log->modelHash())
    inputError(log_path + ": model hash mismatch: the log was recorded with " + io::hex64(r.log->modelHash()) + ", " + model_path +
               " now gives " + io::hex64(r.runner->modelHash()) + " (the poses would not be the run's)");
  const io::LogLayout& layout = r.log->layout();
  if (layout.index("t") != 1 || static_cast<int>(layout.size()) < 2 + r.runner->world().model().nq)
    inputError(log_path + ": the record layout does not start with step, t, q");
  return r;
}

// The record shown at each frame t0 + k/fps (the nearest), and the last one.
std::vector<long> frameRecords(const io::LogReader& log, double dt, double fps) {
  const int f_t = log.layout().index("t");
  const long n = log.numRecords();
  const double t_first = log.f64(0, f_t), t_last = log.f64(n - 1, f_t);
  const long frames = static_cast<long>(std::floor((t_last - t_first) * fps + 1e-6)) + 1;
  if (frames > kMaxFrames)
    usageError("--fps " + fmt(fps) + " gives " + std::to_string(frames) + " frames, more than " + std::to_string(kMaxFrames));
  std::vector<long> rec;
  for (long k = 0; k < frames; ++k) {
    const double t = t_first + static_cast<double>(k) / fps;
    rec.push_back(std::clamp(static_cast<long>(std::lround((t - t_first) / dt)), 0L, n - 1));
  }
  if (rec.back() != n - 1) rec.push_back(n - 1);  // the last state is always shown
  return rec;
}

// ---- the frames ----

struct SoleFields {
  int ft, zmp, points, sliding;
};

std::vector<SoleFields> soleFields(const io::LogReader& log, const std::vector<sim::Sole>& soles) {
  std::vector<SoleFields> out;
  for (const sim::Sole& s : soles) {
    const std::string& nm = s.spec.name;
    const io::LogLayout& l = log.layout();
    out.push_back({l.index("ft." + nm + ".tx"), l.index("zmp." + nm + ".wx"), l.index("contact." + nm + ".points"),
                   l.index("contact." + nm + ".sliding")});
    if (out.back().ft < 0 || out.back().zmp < 0 || out.back().points < 0 || out.back().sliding < 0)
      inputError(log.path() + ": no ft/zmp/contact fields for sole '" + nm + "'");
  }
  return out;
}

// Each contact point's status at the frames' records (records.size() x the
// world's points), by replaying the run (scenario::replayLog: the recorded
// external wrenches fed back, every record compared with the log's). Empty,
// with the reason in `why`, when the run cannot be replayed here (this build's
// steps differ from the log's, say).
std::vector<std::uint8_t> replayedStatus(scenario::Runner& run, const io::LogReader& log, const std::vector<long>& rec,
                                         std::string& why) {
  if (rec.empty()) return {};
  std::vector<std::uint8_t> out;
  out.reserve(rec.size() * static_cast<std::size_t>(run.world().contact().numPoints()));
  std::size_t next = 0;  // the next frame to fill
  scenario::ReplayResult r;
  try {
    r = scenario::replayLog(run, log, [&](long i) {
      const auto& points = run.world().state().contact;  // the soles' points, then the geometries' slots
      const std::size_t np = static_cast<std::size_t>(run.world().contact().numPoints());
      for (; next < rec.size() && rec[next] == i; ++next)
        for (std::size_t k = 0; k < np; ++k) out.push_back(static_cast<std::uint8_t>(points[k].status));
      return next < rec.size();
    });
  } catch (const std::exception& e) {
    why = "the run cannot be replayed: " + io::oneLine(e.what());
    return {};
  }
  if (r.outcome == scenario::ReplayResult::Outcome::Differs) {
    why = "this build's replay differs from the log at step " + std::to_string(r.step) + ": " + r.what;
    return {};
  }
  if (next < rec.size()) {
    why = "the replay ended before the last frame";
    return {};
  }
  return out;
}

// The log counts the touching points per sole (sliding ones included) and the
// sliding ones: the deepest are taken as touching, the shallowest of those as
// sliding.
std::vector<std::uint8_t> estimatedStatus(const sim::Sole& sole, const Transform& X_WS, const Transform& X_WG, std::uint64_t touching_n,
                                          std::uint64_t sliding_n) {
  const std::size_t np = sole.points.size();
  std::vector<std::pair<double, std::size_t>> depth;
  for (std::size_t p = 0; p < np; ++p) depth.emplace_back(-X_WG.actInvPoint(X_WS.actPoint(sole.points[p])).z(), p);
  std::stable_sort(depth.begin(), depth.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
  const std::size_t touching = std::min<std::size_t>(np, static_cast<std::size_t>(touching_n));
  const std::size_t sliding = std::min<std::size_t>(touching, static_cast<std::size_t>(sliding_n));
  std::vector<std::uint8_t> st(np, 0);
  for (std::size_t r = 0; r < touching; ++r) st[depth[r].second] = r >= touching - sliding ? 2 : 1;
  return st;
}

struct Frames {
  std::vector<double> t;
  std::vector<std::int32_t> record;
  std::vector<float> link_pose, ground_pose, sole_pose, force, com, zmp;
  std::vector<std::uint8_t> contact, zmp_valid;
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);  // link origins over the run
};

// Every array of the page at each frame's record: the engine's forward
// kinematics of the logged q, the ground's pose, the soles, their points'
// statuses (`replayed`, else estimated), forces, CoG and ZMP.
Frames computeFrames(const scenario::Runner& runner, const io::LogReader& log, const std::vector<long>& rec,
                     const std::vector<int>& link_frames, const std::vector<std::uint8_t>& replayed) {
  const sim::World& world = runner.world();
  const Model& model = world.model();
  const auto& soles = world.contact().soles();
  const std::vector<SoleFields> fields = soleFields(log, soles);
  const std::size_t npoints = static_cast<std::size_t>(world.contact().numPoints());
  const int f_t = 1, f_q = 2;  // q follows step and t (docs/logs.md)
  const std::shared_ptr<const sim::Ground> ground = runner.ground();
  Data data(model);
  VecX q(model.nq);
  Frames fr;
  for (std::size_t k = 0; k < rec.size(); ++k) {
    const long i = rec[k];
    const double t = log.f64(i, f_t);
    for (int j = 0; j < model.nq; ++j) q[j] = log.f64(i, f_q + j);
    if (!q.allFinite()) inputError(log.path() + ": record " + std::to_string(i) + ": q is not finite");
    centerOfMass(model, data, q);  // forwardKinematics(q) + data.com
    updateFramePlacements(model, data);
    fr.t.push_back(t);
    fr.record.push_back(static_cast<std::int32_t>(i));
    for (int f : link_frames) {
      const Transform& X = data.oMf[static_cast<std::size_t>(f)];
      pushPose(fr.link_pose, X);
      fr.lo = fr.lo.cwiseMin(X.p);
      fr.hi = fr.hi.cwiseMax(X.p);
    }
    Transform X_WG;
    Motion v_WG;
    ground->evaluate(t, X_WG, v_WG);
    pushPose(fr.ground_pose, X_WG);
    for (int c = 0; c < 3; ++c) fr.com.push_back(static_cast<float>(data.com[c]));
    Vec3 zsum = Vec3::Zero();
    double fsum = 0.0;
    for (std::size_t s = 0; s < soles.size(); ++s) {
      const sim::Sole& sole = soles[s];
      const SoleFields& sf = fields[s];
      const Transform X_WS = data.oMi[static_cast<std::size_t>(sole.body)] * sole.sole_in_body;
      pushPose(fr.sole_pose, X_WS);
      if (!replayed.empty()) {
        const auto first = replayed.begin() + static_cast<long>(k * npoints + static_cast<std::size_t>(sole.first_point));
        fr.contact.insert(fr.contact.end(), first, first + static_cast<long>(sole.points.size()));
      } else {
        const auto st = estimatedStatus(sole, X_WS, X_WG, log.bits(i, sf.points), log.bits(i, sf.sliding));
        fr.contact.insert(fr.contact.end(), st.begin(), st.end());
      }
      // The ground's force on the foot (the sensor reads the foot's on the ground).
      const Transform& X_WF = data.oMf[static_cast<std::size_t>(world.sensorFrame(static_cast<int>(s)))];
      const Vec3 f_sensor(log.f64(i, sf.ft + 3), log.f64(i, sf.ft + 4), log.f64(i, sf.ft + 5));
      const Vec3 f_world = -(X_WF.R * f_sensor);
      const bool valid = log.bits(i, sf.zmp + 3) != 0;
      const Vec3 zw(log.f64(i, sf.zmp), log.f64(i, sf.zmp + 1), log.f64(i, sf.zmp + 2));
      const Vec3 at = valid ? zw : X_WS.p;
      for (int c = 0; c < 3; ++c) fr.force.push_back(static_cast<float>(at[c]));
      for (int c = 0; c < 3; ++c) fr.force.push_back(static_cast<float>(f_world[c]));
      const double fn = log.f64(i, sf.ft + 6);
      if (valid && fn > 0) {
        zsum += fn * zw;
        fsum += fn;
      }
    }
    const Vec3 z = fsum > 0 ? Vec3(zsum / fsum) : Vec3::Zero();
    for (int c = 0; c < 3; ++c) fr.zmp.push_back(static_cast<float>(z[c]));
    fr.zmp_valid.push_back(fsum > 0 ? 1 : 0);
  }
  return fr;
}

// ---- the run's other files ----

struct RunOutputsRead {
  std::unique_ptr<Table> csv;
  json summary = nullptr;
};

// summary.json and signals.csv beside the log, when they are the log's run:
// summary.json's run_hash must be the log's, and signals.csv (written with it)
// must span the log's time. Either failing, both are left out of the page with
// one warning naming the file and the hashes (or times).
RunOutputsRead readRunOutputs(const fs::path& folder, const io::LogReader& log, double dt, std::vector<std::string>& warnings) {
  RunOutputsRead r;
  std::error_code ec;
  const fs::path sum_path = folder / "summary.json", csv_path = folder / "signals.csv";
  const bool has_summary = fs::is_regular_file(sum_path, ec), has_csv = fs::is_regular_file(csv_path, ec);
  if (has_summary) {
    try {
      r.summary = json::parse(readText(sum_path.string(), "summary file"));
    } catch (const json::exception& e) {
      inputError(sum_path.string() + ": not valid JSON: " + e.what());
    }
    // A resumed run's log holds the tail; its summary's run hash covers the whole run.
    const std::string log_hash = io::hex64(scenario::wholeRunHash(log));
    const json h = r.summary.is_object() ? r.summary.value("run_hash", json(nullptr)) : json(nullptr);
    const std::string sum_hash = h.is_string() ? h.get<std::string>() : "(none)";
    if (sum_hash != log_hash) {
      warnings.push_back(sum_path.string() + ": run_hash " + sum_hash + " is not the log's (" + log.path() + ": " + log_hash +
                         "): it is another run's; summary.json" + (has_csv ? " and signals.csv" : "") +
                         " left out of the page (the plots are the log's)");
      r.summary = nullptr;
      return r;
    }
  }
  if (has_csv) {
    r.csv = std::make_unique<Table>(readCsv(csv_path.string()));
    const auto& tc = r.csv->cols[0];
    const int f_t = log.layout().index("t");
    const double t0 = log.f64(0, f_t), t1 = log.f64(log.numRecords() - 1, f_t);
    // The controller ticks lie on the log's steps: the first row within a step
    // of the log's start, none after its end.
    const bool spans = !tc.empty() && std::fabs(tc.front() - t0) <= dt * (1 + 1e-9) && tc.back() <= t1 + 1e-9 * std::max(1.0, t1);
    if (!spans) {
      warnings.push_back(csv_path.string() + ": its rows (t " + (tc.empty() ? std::string("none") : fmt(tc.front()) + " to " + fmt(tc.back())) +
                         ") are not the log's run (t " + fmt(t0) + " to " + fmt(t1) + "); left out of the page (the plots are the log's)");
      r.csv.reset();
    }
  }
  return r;
}

// ---- the page ----

json soleJson(const std::vector<sim::Sole>& soles) {
  json out = json::array();
  for (const auto& s : soles) {
    json pts = json::array();
    for (const Vec3& p : s.points) pts.push_back({p.x(), p.y(), p.z()});
    out.push_back({{"name", s.spec.name}, {"length", s.spec.length}, {"width", s.spec.width}, {"points", pts}});
  }
  return out;
}

void replaceOnce(std::string& page, const std::string& marker, const std::string& text, const std::string& template_path) {
  const std::size_t at = page.find(marker);
  if (at == std::string::npos) inputError(template_path + ": the page template has no " + marker);
  page.replace(at, marker.size(), text);
}

std::string fillTemplate(ViewerFiles files, const std::string& title, const json& data) {
  std::string data_text = data.dump();
  replaceAll(data_text, "</", "<\\/");
  replaceAll(data_text, "<!--", "<\\u0021--");
  std::string& page = files.page;
  replaceAll(page, "{{TITLE}}", htmlEscape(title));
  replaceOnce(page, "<!--FULCRUM:STYLE-->", "<style>\n" + scriptSafe(files.style) + "\n</style>", files.template_path);
  replaceOnce(page, "<!--FULCRUM:DATA-->", "<script type=\"application/json\" id=\"fulcrum-data\">" + data_text + "</script>",
              files.template_path);
  replaceOnce(page, "<!--FULCRUM:MODULES-->", files.modules, files.template_path);
  return page;
}

void writePage(const std::string& path, const std::string& page) {
  try {
    io::writeFileAtomic(path, page);
  } catch (const std::exception& e) {
    inputError(path + ": cannot write output file: " + e.what());
  }
}

}  // namespace

std::string defaultViewerDir() {
  if (const char* env = std::getenv("FULCRUM_VIEWER_DIR"); env && *env) return env;
  if (const char* env = std::getenv("FULCRUM_DATA_DIR"); env && *env) return (fs::path(env) / "viewer").string();
  // share/fulcrum/viewer beside this library: an installed prefix's
  // (<libdir>/FULCRUM_VIEW_LIB_TO_DATA), or the build tree's (<build>/lib/../share).
  Dl_info info{};
  if (dladdr(reinterpret_cast<const void*>(&defaultViewerDir), &info) && info.dli_fname) {
    std::error_code ec;
    const fs::path lib_dir = fs::weakly_canonical(fs::path(info.dli_fname), ec).parent_path();
    for (const fs::path& d : {lib_dir / FULCRUM_VIEW_LIB_TO_DATA / "viewer", lib_dir / ".." / "share" / "fulcrum" / "viewer"})
      if (fs::is_directory(d, ec)) return d.lexically_normal().string();
    return (lib_dir / FULCRUM_VIEW_LIB_TO_DATA / "viewer").lexically_normal().string();
  }
  return "share/fulcrum/viewer";
}

ViewResult writeView(const ViewOptions& opt) {
  if (!(opt.fps > 0.0) || opt.fps > 1000.0) usageError("--fps must be in (0, 1000], got " + fmt(opt.fps));
  ViewResult res;
  const RunPaths paths = locateRun(opt);
  // The page's files first: a missing library fails before any work.
  ViewerFiles files = loadViewerFiles(opt.viewer_dir.empty() ? defaultViewerDir() : opt.viewer_dir);
  const std::string log_str = paths.log.string();
  OpenRun run = openRun(log_str);
  const io::LogReader& log = *run.log;
  scenario::Runner& runner = *run.runner;
  const Model& model = runner.world().model();
  const std::string model_path = runner.spec().model_path;
  res.warnings = run.warnings;

  Geometry geo = robotGeometry(model, runner.urdfBytes(), model_path);
  std::vector<std::string> page_warnings = res.warnings;  // the loader's, then each mesh problem
  page_warnings.insert(page_warnings.end(), geo.page_warnings.begin(), geo.page_warnings.end());
  res.warnings.insert(res.warnings.end(), geo.warnings.begin(), geo.warnings.end());

  const double dt = runner.world().config().dt;
  const std::vector<long> rec = frameRecords(log, dt, opt.fps);
  res.frames = static_cast<long>(rec.size());
  // The points' statuses: from a replay of the run, else estimated from the
  // logged counts, with a warning.
  std::string why = "no replay of the run was asked for";
  std::vector<std::uint8_t> status;
  if (opt.replay) status = replayedStatus(runner, log, rec, why);
  const std::size_t npoints = static_cast<std::size_t>(runner.world().contact().numPoints());
  if (!status.empty() && status.size() != rec.size() * npoints) {
    why = "the replay gave " + std::to_string(status.size()) + " statuses for " + std::to_string(rec.size() * npoints);
    status.clear();
  }
  if (status.empty() && npoints > 0)
    res.warnings.push_back(log_str + ": contact point statuses estimated from the logged counts (" + why + ")");
  const Frames fr = computeFrames(runner, log, rec, geo.link_frames, status);

  std::vector<std::string> file_warnings;
  const RunOutputsRead outputs = readRunOutputs(paths.folder, log, dt, file_warnings);
  res.warnings.insert(res.warnings.end(), file_warnings.begin(), file_warnings.end());
  page_warnings.insert(page_warnings.end(), file_warnings.begin(), file_warnings.end());
  const auto& soles = runner.world().contact().soles();
  const json plots = plotData(choosePlots(opt.signals, outputs.csv.get(), log, soles), outputs.csv.get(), log);

  std::error_code ec;
  const int f_t = 1;
  const json d = {
      {"format", "fulcrum-view"},
      {"format_version", 2},
      {"scenario", runner.spec().name},
      {"description", runner.spec().description},
      {"robot", model.name},
      {"model_path", model_path},
      {"log", fs::absolute(paths.log, ec).lexically_normal().string()},
      {"dt", dt},
      {"fps", opt.fps},
      {"frames", res.frames},
      {"records", log.numRecords()},
      {"first_step", log.firstStep()},
      {"t_first", log.f64(0, f_t)},
      {"t_last", log.f64(log.numRecords() - 1, f_t)},
      {"completed", log.completed()},
      {"error", log.error()},
      {"mass", model.totalMass()},
      {"bounds", {fr.lo.x(), fr.lo.y(), fr.lo.z(), fr.hi.x(), fr.hi.y(), fr.hi.z()}},
      {"floating", runner.spec().floating},
      {"summary", outputs.summary},
      {"warnings", page_warnings},
      {"links", geo.links},
      {"meshes", geo.meshes},
      {"frame_t", b64(fr.t)},
      {"frame_record", b64(fr.record)},
      {"link_pose", b64(fr.link_pose)},
      {"ground", {{"kind", runner.ground()->kind()}, {"pose", b64(fr.ground_pose)}}},
      {"soles", soleJson(soles)},
      {"sole_pose", b64(fr.sole_pose)},
      {"contact", b64(fr.contact)},
      {"force", b64(fr.force)},
      {"com", b64(fr.com)},
      {"zmp", b64(fr.zmp)},
      {"zmp_valid", b64(fr.zmp_valid)},
      {"plots", plots},
  };
  const std::string page = fillTemplate(std::move(files), "Fulcrum: " + runner.spec().name, d);
  writePage(paths.out, page);
  res.path = paths.out;
  res.bytes = page.size();
  return res;
}

}  // namespace fulcrum::view
