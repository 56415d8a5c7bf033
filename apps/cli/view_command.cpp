#include "view_command.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <locale>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <nlohmann/json.hpp>

#include "fulcrum/engine/centroidal.h"
#include "fulcrum/engine/kinematics.h"
#include "fulcrum/engine/numbers.h"
#include "fulcrum/io/log.h"
#include "fulcrum/robots/urdf_loader.h"
#include "fulcrum/scenario/scenario.h"

namespace fulcrum::cli {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using sim::LogReader;

constexpr double kMaxPlotRate = 250.0;   // plot samples per second, at most
constexpr long kMaxFrames = 200000;

// ---- small encoders ------------------------------------------------------

std::string base64(const void* data, std::size_t n) {
  static const char* abc = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* p = static_cast<const unsigned char*>(data);
  std::string out;
  out.reserve((n + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < n; i += 3) {
    const std::uint32_t x = (p[i] << 16) | (p[i + 1] << 8) | p[i + 2];
    out += abc[(x >> 18) & 63];
    out += abc[(x >> 12) & 63];
    out += abc[(x >> 6) & 63];
    out += abc[x & 63];
  }
  if (i + 1 == n) {
    const std::uint32_t x = p[i] << 16;
    out += abc[(x >> 18) & 63];
    out += abc[(x >> 12) & 63];
    out += "==";
  } else if (i + 2 == n) {
    const std::uint32_t x = (p[i] << 16) | (p[i + 1] << 8);
    out += abc[(x >> 18) & 63];
    out += abc[(x >> 12) & 63];
    out += abc[(x >> 6) & 63];
    out += '=';
  }
  return out;
}

template <class T>
std::string b64(const std::vector<T>& v) {
  return base64(v.data(), v.size() * sizeof(T));
}

void pushPose(std::vector<float>& out, const Transform& X) {
  const Quat q(X.R);
  for (int k = 0; k < 3; ++k) out.push_back(static_cast<float>(X.p[k]));
  out.push_back(static_cast<float>(q.x()));
  out.push_back(static_cast<float>(q.y()));
  out.push_back(static_cast<float>(q.z()));
  out.push_back(static_cast<float>(q.w()));
}

json poseJson(const Transform& X) {
  const Quat q(X.R);
  return json::array({X.p.x(), X.p.y(), X.p.z(), q.x(), q.y(), q.z(), q.w()});
}

std::string htmlEscape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

void replaceAll(std::string& s, const std::string& from, const std::string& to) {
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size())) s.replace(at, from.size(), to);
}

// Text placed inside <script>: "</script" and "<!--" would end or confuse it.
// Both can only occur inside JS strings, comments or regexps, where "<\/" and
// "<\!--" mean the same.
std::string scriptSafe(std::string s) {
  for (std::size_t at = s.find("</"); at != std::string::npos; at = s.find("</", at + 2)) {
    std::string word = s.substr(at + 2, 6);
    for (char& c : word) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (word == "script") s.replace(at, 2, "<\\/");
  }
  replaceAll(s, "<!--", "<\\!--");
  return s;
}

void replaceOnce(std::string& page, const std::string& marker, const std::string& text, const std::string& template_path) {
  const std::size_t at = page.find(marker);
  if (at == std::string::npos) throw InputError(template_path + ": the page template has no " + marker);
  page.replace(at, marker.size(), text);
}

// ---- meshes ---------------------------------------------------------------

struct Mesh {
  std::vector<float> positions;      // x y z per vertex (scaled)
  std::vector<std::uint32_t> indices;
};

bool endsWithNoCase(const std::string& s, const std::string& suffix) {
  if (s.size() < suffix.size()) return false;
  for (std::size_t i = 0; i < suffix.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(s[s.size() - suffix.size() + i])) != suffix[i]) return false;
  return true;
}

// Binary or ASCII STL. Throws std::runtime_error on a malformed file.
Mesh readStl(const std::string& bytes, const Vec3& scale) {
  Mesh m;
  auto vertex = [&](double x, double y, double z) {
    m.indices.push_back(static_cast<std::uint32_t>(m.positions.size() / 3));
    m.positions.push_back(static_cast<float>(x * scale.x()));
    m.positions.push_back(static_cast<float>(y * scale.y()));
    m.positions.push_back(static_cast<float>(z * scale.z()));
  };
  if (bytes.size() >= 84) {
    std::uint32_t n = 0;
    std::memcpy(&n, bytes.data() + 80, 4);
    if (84 + std::uint64_t{n} * 50 == bytes.size()) {
      for (std::uint32_t t = 0; t < n; ++t) {
        const char* tri = bytes.data() + 84 + std::size_t{t} * 50 + 12;
        for (int v = 0; v < 3; ++v) {
          float xyz[3];
          std::memcpy(xyz, tri + 12 * v, 12);
          if (!std::isfinite(xyz[0]) || !std::isfinite(xyz[1]) || !std::isfinite(xyz[2]))
            throw std::runtime_error("triangle " + std::to_string(t) + ": a vertex is not finite");
          vertex(xyz[0], xyz[1], xyz[2]);
        }
      }
      return m;
    }
  }
  if (bytes.compare(0, 5, "solid") != 0) throw std::runtime_error("neither a binary STL (size does not match its triangle count) nor an ASCII STL");
  std::istringstream in(bytes);
  in.imbue(std::locale::classic());  // numbers in the "C" syntax whatever the global locale
  for (std::string word; in >> word;) {
    if (word != "vertex") continue;
    double x, y, z;
    if (!(in >> x >> y >> z) || !std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
      throw std::runtime_error("bad 'vertex' line");
    vertex(x, y, z);
  }
  if (m.indices.empty() || m.indices.size() % 3 != 0) throw std::runtime_error("no triangles");
  return m;
}

// Wavefront OBJ: v and f lines (polygons as fans; v/vt/vn takes v).
Mesh readObj(const std::string& bytes, const Vec3& scale) {
  Mesh m;
  std::istringstream in(bytes);
  long lineno = 0;
  for (std::string line; std::getline(in, line);) {
    ++lineno;
    std::istringstream ls(line);
    ls.imbue(std::locale::classic());
    std::string tag;
    ls >> tag;
    if (tag == "v") {
      double x, y, z;
      if (!(ls >> x >> y >> z) || !std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
        throw std::runtime_error("line " + std::to_string(lineno) + ": bad vertex");
      m.positions.push_back(static_cast<float>(x * scale.x()));
      m.positions.push_back(static_cast<float>(y * scale.y()));
      m.positions.push_back(static_cast<float>(z * scale.z()));
    } else if (tag == "f") {
      std::vector<std::uint32_t> poly;
      const long nv = static_cast<long>(m.positions.size() / 3);
      for (std::string item; ls >> item;) {
        const long k = std::strtol(item.c_str(), nullptr, 10);
        const long idx = k > 0 ? k - 1 : nv + k;
        if (k == 0 || idx < 0 || idx >= nv)
          throw std::runtime_error("line " + std::to_string(lineno) + ": face index " + item + " out of range");
        poly.push_back(static_cast<std::uint32_t>(idx));
      }
      for (std::size_t i = 2; i < poly.size(); ++i) {
        m.indices.push_back(poly[0]);
        m.indices.push_back(poly[i - 1]);
        m.indices.push_back(poly[i]);
      }
    }
  }
  if (m.indices.empty()) throw std::runtime_error("no faces");
  return m;
}

// Where a URDF mesh filename points: package://PKG/REST against the URDF's
// folder and its parents (a folder named PKG, or holding PKG/) and each
// ROS_PACKAGE_PATH entry; file://ABS; a relative path against the URDF's folder.
std::vector<fs::path> meshCandidates(const std::string& filename, const fs::path& urdf_dir) {
  std::vector<fs::path> out;
  const std::string pkg_prefix = "package://", file_prefix = "file://";
  if (filename.rfind(pkg_prefix, 0) == 0) {
    const std::string rest = filename.substr(pkg_prefix.size());
    const std::size_t slash = rest.find('/');
    if (slash == std::string::npos) return out;
    const std::string pkg = rest.substr(0, slash), inside = rest.substr(slash + 1);
    for (fs::path d = urdf_dir; !d.empty(); d = d.parent_path()) {
      if (d.filename() == pkg) out.push_back(d / inside);
      out.push_back(d / pkg / inside);
      if (d == d.parent_path()) break;
    }
    if (const char* rpp = std::getenv("ROS_PACKAGE_PATH")) {
      std::stringstream ss(rpp);
      for (std::string e; std::getline(ss, e, ':');) {
        if (e.empty()) continue;
        const fs::path d(e);
        if (d.filename() == pkg) out.push_back(d / inside);
        out.push_back(d / pkg / inside);
      }
    }
    return out;
  }
  if (filename.rfind(file_prefix, 0) == 0) {
    out.emplace_back(filename.substr(file_prefix.size()));
    return out;
  }
  const fs::path p(filename);
  out.push_back(p.is_absolute() ? p : urdf_dir / p);
  return out;
}

// ---- signals ----------------------------------------------------------------

struct Table {
  std::string source;
  std::vector<std::string> names;
  std::vector<std::vector<double>> cols;  // one per name
  int index(const std::string& n) const {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == n) return static_cast<int>(i);
    return -1;
  }
};

Table readCsv(const std::string& path) {
  Table t;
  t.source = path;
  std::istringstream in(readFile(path, "signals file"));
  std::string line;
  if (!std::getline(in, line)) throw InputError(path + ": empty signals file");
  {
    std::stringstream hs(line);
    for (std::string n; std::getline(hs, n, ',');) t.names.push_back(n);
  }
  t.cols.resize(t.names.size());
  long row = 1;
  while (std::getline(in, line)) {
    ++row;
    if (line.empty()) continue;
    std::stringstream rs(line);
    std::size_t c = 0;
    for (std::string cell; std::getline(rs, cell, ','); ++c) {
      if (c >= t.names.size()) throw InputError(path + ": line " + std::to_string(row) + ": more cells than columns");
      double x = 0.0;
      if (parseNumber(cell, x) != NumberStatus::Ok) throw InputError(path + ": line " + std::to_string(row) + ": column '" + t.names[c] + "': not a number: '" + cell + "'");
      t.cols[c].push_back(x);
    }
    if (c != t.names.size()) throw InputError(path + ": line " + std::to_string(row) + ": " + std::to_string(c) + " cells, expected " + std::to_string(t.names.size()));
  }
  if (t.index("t") != 0) throw InputError(path + ": the first column is not 't'");
  return t;
}

struct PlotSpec {
  std::string title;
  std::vector<std::string> series;
};

// ---- the page -------------------------------------------------------------------

std::string viewerDir(const ViewOptions& opt) {
  if (!opt.viewer_dir.empty()) return opt.viewer_dir;
  if (const char* env = std::getenv("FULCRUM_VIEWER_DIR"); env && *env) return env;
  return dataPath("viewer");
}

std::string viewerFile(const std::string& dir, const std::string& rel) {
  const std::string p = (fs::path(dir) / rel).string();
  std::error_code ec;
  if (!fs::is_regular_file(p, ec))
    throw InputError(p + ": missing: the viewer's files are not there (run 'npm ci' in viewer/, as scripts/setup.sh does; "
                         "or give --viewer-dir DIR or FULCRUM_VIEWER_DIR, a folder with src/ and node_modules/)");
  return readFile(p, "viewer file");
}

// The links as the page draws them: per link frame of the model (model
// order) its shapes from the URDF's visuals, meshes read, and boxes from the
// inertia where a link has no drawable visual.
struct Geometry {
  json links = json::array(), meshes = json::array();
  std::vector<int> link_frames;            // model frame of each entry of links
  std::vector<std::string> warnings;       // for stderr (one line per kind of problem)
  std::vector<std::string> page_warnings;  // each mesh problem, for the page
};

Geometry robotGeometry(const Model& model, const std::string& urdf_bytes, const std::string& model_path) {
  std::error_code ec;
  std::vector<robots::LinkVisuals> visuals;
  try {
    visuals = robots::loadUrdfVisuals(urdf_bytes, model_path);
  } catch (const ModelError& e) {
    throw InputError(oneLine(e.what()));
  }
  std::map<std::string, const robots::LinkVisuals*> by_link;
  for (const auto& lv : visuals) by_link[lv.link] = &lv;
  const fs::path urdf_dir = fs::path(model_path).parent_path();
  Geometry out;
  json& links = out.links;
  json& meshes = out.meshes;
  std::vector<int>& link_frames = out.link_frames;
  std::map<std::string, int> mesh_index;  // resolved path -> index in meshes
  std::vector<std::string> no_visual, mesh_problems;
  for (int f = 0; f < static_cast<int>(model.frames.size()); ++f) {
    const Frame& fr = model.frames[static_cast<std::size_t>(f)];
    if (fr.kind != Frame::Kind::Link) continue;
    json link = {{"name", fr.name}, {"shapes", json::array()}};
    const auto it = by_link.find(fr.name);
    const robots::LinkVisuals* lv = it == by_link.end() ? nullptr : it->second;
    // A box with the link's inertia (uniform density), or nothing when massless.
    auto inertiaBox = [&](const std::string& why) {
      if (!lv || !(lv->mass > 0.0)) return false;
      Eigen::SelfAdjointEigenSolver<Mat3> es(lv->inertia);
      const Vec3 I = es.eigenvalues();
      Mat3 R = es.eigenvectors();
      if (R.determinant() < 0) R.col(2) = -R.col(2);
      Vec3 d;
      for (int k = 0; k < 3; ++k) {
        const double s = 6.0 * (I.sum() - 2.0 * I[k]) / lv->mass;
        d[k] = std::clamp(std::sqrt(std::max(s, 0.0)), 0.01, 2.0);
      }
      const Transform X = lv->inertial_frame * Transform(R, Vec3::Zero());
      link["shapes"].push_back({{"kind", "box"}, {"origin", poseJson(X)}, {"size", {d.x(), d.y(), d.z()}},
                                {"color", nullptr}, {"fallback", why}});
      return true;
    };
    bool drawn = false;
    if (lv) {
      for (const robots::VisualShape& v : lv->shapes) {
        json s = {{"origin", poseJson(v.origin)}, {"size", {v.size.x(), v.size.y(), v.size.z()}}};
        s["color"] = v.has_color ? json::array({v.rgba[0], v.rgba[1], v.rgba[2], v.rgba[3]}) : json(nullptr);
        using K = robots::VisualShape::Kind;
        if (v.kind == K::Box) s["kind"] = "box";
        if (v.kind == K::Cylinder) s["kind"] = "cylinder";
        if (v.kind == K::Sphere) s["kind"] = "sphere";
        if (v.kind == K::Mesh) {
          std::string found, why;
          for (const fs::path& c : meshCandidates(v.mesh_filename, urdf_dir))
            if (fs::is_regular_file(c, ec)) {
              found = c.lexically_normal().string();
              break;
            }
          if (found.empty()) {
            why = "mesh '" + v.mesh_filename + "' not found";
          } else if (!endsWithNoCase(found, ".stl") && !endsWithNoCase(found, ".obj")) {
            why = "mesh '" + found + "': only STL and OBJ meshes are read";
          } else {
            const std::string key = found + "|" + fmt(v.mesh_scale.x()) + "," + fmt(v.mesh_scale.y()) + "," + fmt(v.mesh_scale.z());
            auto mi = mesh_index.find(key);
            if (mi == mesh_index.end()) {
              try {
                const std::string bytes = readFile(found, "mesh file");
                const Mesh m = endsWithNoCase(found, ".stl") ? readStl(bytes, v.mesh_scale) : readObj(bytes, v.mesh_scale);
                meshes.push_back({{"source", found}, {"positions", b64(m.positions)}, {"indices", b64(m.indices)}});
                mi = mesh_index.emplace(key, static_cast<int>(meshes.size()) - 1).first;
              } catch (const std::exception& e) {
                why = "mesh '" + found + "': " + oneLine(e.what());
              }
            }
            if (why.empty()) {
              s["kind"] = "mesh";
              s["mesh"] = mi->second;
            }
          }
          if (!why.empty()) {
            const bool boxed = inertiaBox(why);
            mesh_problems.push_back("link '" + fr.name + "': " + why + (boxed ? " (a box from its inertia)" : " (massless: not drawn)"));
            drawn = drawn || boxed;
            continue;
          }
        }
        link["shapes"].push_back(s);
        drawn = true;
      }
    }
    if (!drawn && (!lv || lv->shapes.empty()) && inertiaBox("no <visual>")) {
      no_visual.push_back(fr.name);
    }
    links.push_back(link);
    link_frames.push_back(f);
  }
  // On stderr one line for all the meshes that could not be drawn; the page lists each.
  for (const std::string& m : mesh_problems) out.page_warnings.push_back(model_path + ": " + m);
  if (!mesh_problems.empty()) {
    std::string list;
    for (std::size_t i = 0; i < mesh_problems.size() && i < 3; ++i) list += (i ? "; " : "") + mesh_problems[i];
    if (mesh_problems.size() > 3) list += "; and " + std::to_string(mesh_problems.size() - 3) + " more (listed in the page)";
    out.warnings.push_back(model_path + ": " + std::to_string(mesh_problems.size()) + " mesh visual(s) not drawn as meshes: " + list);
  }
  if (!no_visual.empty()) {
    std::string list;
    for (std::size_t i = 0; i < no_visual.size() && i < 6; ++i) list += (i ? ", '" : "'") + no_visual[i] + "'";
    if (no_visual.size() > 6) list += ", ...";
    out.warnings.push_back(model_path + ": " + std::to_string(no_visual.size()) + " link(s) without <visual> (" + list +
                           ") drawn as boxes from their inertia");
    out.page_warnings.push_back(out.warnings.back());
  }

  return out;
}

// The plots: --signals (one plot), else torque, ZMP, CoG and angular momentum
// from signals.csv, else (a bare .flog) F/T torques, ZMPs and the base from the log.
std::vector<PlotSpec> choosePlots(const std::string& signals, const Table* csv, const LogReader& log,
                                  const std::vector<sim::Sole>& soles) {
  const sim::LogLayout& layout = log.layout();
  std::vector<PlotSpec> plots;
  if (!signals.empty()) {
    PlotSpec p{"Signals", {}};
    std::stringstream ss(signals);
    for (std::string item; std::getline(ss, item, ',');) {
      item.erase(0, item.find_first_not_of(' '));
      item.erase(item.find_last_not_of(' ') + 1);
      if (item.empty()) throw UsageError("--signals: empty signal name in '" + signals + "'");
      if (csv && csv->index(item) < 0) {
        std::string columns;
        for (std::size_t c = 1; c < csv->names.size() && c < 40; ++c) columns += (c > 1 ? ", " : "") + csv->names[c];
        if (csv->names.size() > 40) columns += ", ...";
        throw InputError(csv->source + ": no signal '" + item + "' (the columns of signals.csv: " + columns + ")");
      }
      if (!csv && layout.index(item) < 0)
        throw InputError(log.path() + ": no signal '" + item + "' (list the log's with 'fulcrum log-csv " + log.path() +
                         " --list')");
      p.series.push_back(item);
    }
    plots.push_back(p);
  } else if (csv) {
    auto prefixed = [&](const std::vector<std::string>& prefixes) {
      std::vector<std::string> out;
      for (const std::string& nm : csv->names)
        for (const std::string& pre : prefixes)
          if (nm.rfind(pre, 0) == 0) out.push_back(nm);
      return out;
    };
    PlotSpec torque{"Contact torque, desired vs measured [N m]", {}};
    for (const std::string& nm : csv->names)
      if (nm.rfind("tau_d_", 0) == 0) {
        torque.series.push_back(nm);
        const std::string meas = "tau_" + nm.substr(6);
        if (csv->index(meas) >= 0) torque.series.push_back(meas);
      }
    if (!torque.series.empty()) plots.push_back(torque);
    PlotSpec zp{"ZMP, sole frame [m]", prefixed({"zmp_x.", "zmp_y."})};
    if (!zp.series.empty()) plots.push_back(zp);
    PlotSpec cg{"CoG [m]", prefixed({"com_x", "com_y", "com_z"})};
    if (!cg.series.empty()) plots.push_back(cg);
    PlotSpec am{"Angular momentum about the support point [kg m²/s]", prefixed({"L_x", "L_y", "L_z"})};
    if (!am.series.empty()) plots.push_back(am);
  } else {
    PlotSpec torque{"F/T torque (log) [N m]", {}}, zp{"ZMP, world (log) [m]", {}};
    for (const auto& s : soles) {
      torque.series.push_back("ft." + s.spec.name + ".tx");
      torque.series.push_back("ft." + s.spec.name + ".ty");
      zp.series.push_back("zmp." + s.spec.name + ".wx");
      zp.series.push_back("zmp." + s.spec.name + ".wy");
    }
    if (!torque.series.empty()) plots.push_back(torque);
    if (!zp.series.empty()) plots.push_back(zp);
    if (layout.index("q.base.x") >= 0) plots.push_back({"Base position (log) [m]", {"q.base.x", "q.base.y", "q.base.z"}});
  }
  return plots;
}

// Each plot's samples (Float32, at most kMaxPlotRate per second).
json plotData(const std::vector<PlotSpec>& plots, const Table* csv, const LogReader& log) {
  const sim::LogLayout& layout = log.layout();
  const int f_t = layout.index("t");
  const long n = log.numRecords();
  const double t_first = log.f64(0, f_t), t_last = log.f64(n - 1, f_t);
  json out = json::array();
  for (const PlotSpec& p : plots) {
    std::vector<float> t;
    std::vector<std::vector<float>> ys(p.series.size());
    if (csv) {
      const auto& tc = csv->cols[0];
      const double span = tc.size() > 1 ? tc.back() - tc.front() : 0.0;
      const std::size_t every = span > 0 ? std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(static_cast<double>(tc.size()) / (span * kMaxPlotRate)))) : 1;
      for (std::size_t r = 0; r < tc.size(); r += every) {
        t.push_back(static_cast<float>(tc[r]));
        for (std::size_t k = 0; k < p.series.size(); ++k) ys[k].push_back(static_cast<float>(csv->cols[static_cast<std::size_t>(csv->index(p.series[k]))][r]));
      }
    } else {
      const double span = t_last - t_first;
      const long every = span > 0 ? std::max<long>(1, static_cast<long>(std::ceil(static_cast<double>(n) / (span * kMaxPlotRate)))) : 1;
      std::vector<int> idx;
      for (const std::string& s : p.series) idx.push_back(layout.index(s));
      for (long r = 0; r < n; r += every) {
        t.push_back(static_cast<float>(log.f64(r, f_t)));
        for (std::size_t k = 0; k < idx.size(); ++k) {
          const sim::LogField& fd = layout.fields()[static_cast<std::size_t>(idx[k])];
          const double x = fd.type == sim::FieldType::F64 ? log.f64(r, idx[k]) : static_cast<double>(log.bits(r, idx[k]));
          ys[k].push_back(static_cast<float>(x));
        }
      }
    }
    json y = json::array();
    for (const auto& col : ys) y.push_back(b64(col));
    out.push_back({{"title", p.title}, {"series", p.series}, {"t", b64(t)}, {"y", y}});
  }

  return out;
}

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
  if (!(opt.fps > 0.0) || opt.fps > 1000.0) throw UsageError("--fps must be in (0, 1000], got " + fmt(opt.fps));
  ViewResult res;
  // Where the log is, and what else the run folder has.
  std::error_code ec;
  fs::path log_path(opt.run), folder;
  if (fs::is_directory(opt.run, ec)) {
    folder = opt.run;
    log_path = folder / "run.flog";
    if (!fs::exists(log_path, ec))
      throw InputError(opt.run + ": no run.flog in this folder (give a 'fulcrum run' output folder or a .flog)");
  } else {
    if (!fs::exists(opt.run, ec)) throw InputError(opt.run + ": cannot open log: no such file or folder");
    folder = log_path.parent_path();
    if (folder.empty()) folder = ".";
  }
  const std::string out = opt.out.empty() ? (folder / "view.html").string() : opt.out;
  // The page's files first: a missing library fails before any work.
  const std::string vdir = viewerDir(opt);
  const std::string template_path = (fs::path(vdir) / "src/index.html").string();
  std::string page = viewerFile(vdir, "src/index.html");
  const std::vector<std::pair<std::string, std::string>> modules = {
      {"three/core", "node_modules/three/build/three.core.js"},
      {"three", "node_modules/three/build/three.module.js"},
      {"three/addons/controls/OrbitControls.js", "node_modules/three/examples/jsm/controls/OrbitControls.js"},
      {"uplot", "node_modules/uplot/dist/uPlot.esm.js"},
      {"@fulcrum/scene.js", "src/scene.js"},
      {"@fulcrum/plots.js", "src/plots.js"},
      {"@fulcrum/viewer.js", "src/viewer.js"},
  };
  std::string module_text;
  for (const auto& [name, rel] : modules) {
    std::string src = viewerFile(vdir, rel);
    module_text += "<script type=\"text/plain\" data-module=\"" + name + "\">\n" + scriptSafe(std::move(src)) + "\n</script>\n";
  }
  const std::string style = viewerFile(vdir, "node_modules/uplot/dist/uPlot.min.css") + "\n" + viewerFile(vdir, "src/viewer.css");

  const std::string log_str = log_path.string();
  std::unique_ptr<LogReader> log_ptr;
  try {
    log_ptr = std::make_unique<LogReader>(log_str);
  } catch (const sim::LogError& e) {
    throw InputError(oneLine(e.what()));
  }
  const LogReader& log = *log_ptr;
  if (log.numRecords() < 1) throw InputError(log_str + ": the log has no records");
  std::unique_ptr<scenario::Runner> runner;
  try {
    runner = scenario::makeReplayRunner(log.header(), log_str);
  } catch (const scenario::ScenarioError& e) {
    throw InputError(oneLine(e.what()));
  }
  for (const std::string& w : runner->modelWarnings()) res.warnings.push_back(w);
  const sim::World& world = runner->world();
  const Model& model = world.model();
  const std::string model_path = runner->spec().model_path;
  if (runner->modelHash() != log.modelHash())
    throw InputError(log_str + ": model hash mismatch: the log was recorded with " + sim::hex64(log.modelHash()) + ", " +
                     model_path + " now gives " + sim::hex64(runner->modelHash()) + " (the poses would not be the run's)");
  const sim::LogLayout& layout = log.layout();
  const int f_t = layout.index("t");
  const int f_q = 2;  // q follows step and t (docs/logs.md)
  if (f_t != 1 || static_cast<int>(layout.size()) < f_q + model.nq)
    throw InputError(log_str + ": the record layout does not start with step, t, q");

  // ---- robot geometry ----
  Geometry geo = robotGeometry(model, runner->urdfBytes(), model_path);
  std::vector<std::string> page_warnings = res.warnings;  // the loader's, then each mesh problem
  page_warnings.insert(page_warnings.end(), geo.page_warnings.begin(), geo.page_warnings.end());
  res.warnings.insert(res.warnings.end(), geo.warnings.begin(), geo.warnings.end());
  const std::vector<int>& link_frames = geo.link_frames;

  // ---- frames ----
  const long n = log.numRecords();
  const double t_first = log.f64(0, f_t), t_last = log.f64(n - 1, f_t);
  const double dt = world.config().dt;
  long frames = static_cast<long>(std::floor((t_last - t_first) * opt.fps + 1e-6)) + 1;
  if (frames > kMaxFrames) throw UsageError("--fps " + fmt(opt.fps) + " gives " + std::to_string(frames) + " frames, more than " + std::to_string(kMaxFrames));
  std::vector<long> rec;  // record of each frame
  for (long k = 0; k < frames; ++k) {
    const double t = t_first + static_cast<double>(k) / opt.fps;
    rec.push_back(std::clamp(static_cast<long>(std::lround((t - t_first) / dt)), 0L, n - 1));
  }
  if (rec.back() != n - 1) rec.push_back(n - 1);  // the last state is always shown
  frames = static_cast<long>(rec.size());
  res.frames = frames;
  // The points' statuses: from a replay of the run when it replays here bit for
  // bit; else estimated from the logged counts (below), with a warning.
  std::string no_replay;
  const std::vector<std::uint8_t> replayed = replayContactStatus(*runner, log, rec, no_replay);
  const bool exact_status = no_replay.empty();
  const std::size_t npoints = static_cast<std::size_t>(world.contact().numPoints());
  if (!exact_status && world.contact().numPoints() > 0)
    res.warnings.push_back(log_str + ": contact point statuses estimated from the logged counts (" + no_replay + ")");

  const auto& soles = world.contact().soles();
  const std::size_t ns = soles.size();
  std::vector<int> f_ft(ns), f_zmp(ns), f_pts(ns), f_sld(ns);
  for (std::size_t s = 0; s < ns; ++s) {
    const std::string& nm = soles[s].spec.name;
    f_ft[s] = layout.index("ft." + nm + ".tx");
    f_zmp[s] = layout.index("zmp." + nm + ".wx");
    f_pts[s] = layout.index("contact." + nm + ".points");
    f_sld[s] = layout.index("contact." + nm + ".sliding");
    if (f_ft[s] < 0 || f_zmp[s] < 0 || f_pts[s] < 0 || f_sld[s] < 0)
      throw InputError(log_str + ": no ft/zmp/contact fields for sole '" + nm + "'");
  }

  Data data(model);
  VecX q(model.nq);
  std::vector<double> frame_t;
  std::vector<float> link_pose, ground_pose, sole_pose, force, com, zmp;
  std::vector<std::int32_t> frame_rec;
  std::vector<std::uint8_t> contact, zmp_valid;
  const std::shared_ptr<const sim::Ground> ground = runner->ground();
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);  // link origins over the run
  for (long k = 0; k < frames; ++k) {
    const long i = rec[static_cast<std::size_t>(k)];
    const double t = log.f64(i, f_t);
    for (int j = 0; j < model.nq; ++j) q[j] = log.f64(i, f_q + j);
    if (!q.allFinite()) throw InputError(log_str + ": record " + std::to_string(i) + ": q is not finite");
    centerOfMass(model, data, q);  // forwardKinematics(q) + data.com
    updateFramePlacements(model, data);
    frame_t.push_back(t);
    frame_rec.push_back(static_cast<std::int32_t>(i));
    for (int f : link_frames) {
      pushPose(link_pose, data.oMf[static_cast<std::size_t>(f)]);
      lo = lo.cwiseMin(data.oMf[static_cast<std::size_t>(f)].p);
      hi = hi.cwiseMax(data.oMf[static_cast<std::size_t>(f)].p);
    }
    Transform X_WG;
    Motion v_WG;
    ground->evaluate(t, X_WG, v_WG);
    pushPose(ground_pose, X_WG);
    for (int c = 0; c < 3; ++c) com.push_back(static_cast<float>(data.com[c]));
    Vec3 zsum = Vec3::Zero();
    double fsum = 0.0;
    for (std::size_t s = 0; s < ns; ++s) {
      const sim::Sole& sole = soles[s];
      const Transform X_WS = data.oMi[static_cast<std::size_t>(sole.body)] * sole.sole_in_body;
      pushPose(sole_pose, X_WS);
      const std::size_t np = sole.points.size();
      if (exact_status) {
        const std::size_t first = static_cast<std::size_t>(k) * npoints + static_cast<std::size_t>(sole.first_point);
        contact.insert(contact.end(), replayed.begin() + static_cast<long>(first), replayed.begin() + static_cast<long>(first + np));
      } else {
        // The log counts the touching points per sole (sliding ones
        // included) and the sliding ones: the deepest are taken as touching,
        // the shallowest of those as sliding.
        std::vector<std::pair<double, std::size_t>> depth;
        for (std::size_t p = 0; p < np; ++p) depth.emplace_back(-X_WG.actInvPoint(X_WS.actPoint(sole.points[p])).z(), p);
        std::stable_sort(depth.begin(), depth.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
        const std::size_t touching = std::min<std::size_t>(np, static_cast<std::size_t>(log.bits(i, f_pts[s])));
        const std::size_t sliding = std::min<std::size_t>(touching, static_cast<std::size_t>(log.bits(i, f_sld[s])));
        std::vector<std::uint8_t> st(np, 0);
        for (std::size_t r = 0; r < touching; ++r) st[depth[r].second] = r >= touching - sliding ? 2 : 1;
        contact.insert(contact.end(), st.begin(), st.end());
      }
      // The ground's force on the foot (the sensor reads the foot's on the ground).
      const Transform& X_WF = data.oMf[static_cast<std::size_t>(world.sensorFrame(static_cast<int>(s)))];
      const Vec3 f_sensor(log.f64(i, f_ft[s] + 3), log.f64(i, f_ft[s] + 4), log.f64(i, f_ft[s] + 5));
      const Vec3 f_world = -(X_WF.R * f_sensor);
      const bool valid = log.bits(i, f_zmp[s] + 3) != 0;
      const Vec3 zw(log.f64(i, f_zmp[s]), log.f64(i, f_zmp[s] + 1), log.f64(i, f_zmp[s] + 2));
      const Vec3 at = valid ? zw : X_WS.p;
      for (int c = 0; c < 3; ++c) force.push_back(static_cast<float>(at[c]));
      for (int c = 0; c < 3; ++c) force.push_back(static_cast<float>(f_world[c]));
      const double fn = log.f64(i, f_ft[s] + 6);
      if (valid && fn > 0) {
        zsum += fn * zw;
        fsum += fn;
      }
    }
    const Vec3 z = fsum > 0 ? Vec3(zsum / fsum) : Vec3::Zero();
    for (int c = 0; c < 3; ++c) zmp.push_back(static_cast<float>(z[c]));
    zmp_valid.push_back(fsum > 0 ? 1 : 0);
  }

  // ---- plots ----
  std::unique_ptr<Table> csv;
  const fs::path csv_path = folder / "signals.csv";
  if (fs::is_regular_file(csv_path, ec)) csv = std::make_unique<Table>(readCsv(csv_path.string()));
  const json plots_json = plotData(choosePlots(opt.signals, csv.get(), log, soles), csv.get(), log);

  // ---- summary ----
  json summary = nullptr;
  const fs::path sum_path = folder / "summary.json";
  if (fs::is_regular_file(sum_path, ec)) {
    try {
      summary = json::parse(readFile(sum_path.string(), "summary file"));
    } catch (const json::exception& e) {
      throw InputError(sum_path.string() + ": not valid JSON: " + oneLine(e.what()));
    }
  }

  json soles_json = json::array();
  for (const auto& s : soles) {
    json pts = json::array();
    for (const Vec3& p : s.points) pts.push_back({p.x(), p.y(), p.z()});
    soles_json.push_back({{"name", s.spec.name}, {"length", s.spec.length}, {"width", s.spec.width}, {"points", pts}});
  }
  const std::string scenario_name = runner->spec().name;
  json d = {
      {"format", "fulcrum-view"},
      {"format_version", 1},
      {"scenario", scenario_name},
      {"description", runner->spec().description},
      {"robot", model.name},
      {"model_path", model_path},
      {"log", fs::absolute(log_path, ec).lexically_normal().string()},
      {"dt", dt},
      {"fps", opt.fps},
      {"frames", frames},
      {"records", n},
      {"first_step", log.firstStep()},
      {"t_first", t_first},
      {"t_last", t_last},
      {"completed", log.completed()},
      {"error", log.error()},
      {"mass", model.totalMass()},
      {"bounds", {lo.x(), lo.y(), lo.z(), hi.x(), hi.y(), hi.z()}},
      {"floating", runner->spec().floating},
      {"summary", summary},
      {"warnings", page_warnings},
      {"links", geo.links},
      {"meshes", geo.meshes},
      {"frame_t", b64(frame_t)},
      {"frame_record", b64(frame_rec)},
      {"link_pose", b64(link_pose)},
      {"ground", {{"kind", ground->kind()}, {"pose", b64(ground_pose)}}},
      {"soles", soles_json},
      {"sole_pose", b64(sole_pose)},
      {"contact", b64(contact)},
      {"force", b64(force)},
      {"com", b64(com)},
      {"zmp", b64(zmp)},
      {"zmp_valid", b64(zmp_valid)},
      {"plots", plots_json},
  };
  std::string data_text = d.dump();
  replaceAll(data_text, "</", "<\\/");
  replaceAll(data_text, "<!--", "<\\u0021--");

  replaceAll(page, "{{TITLE}}", htmlEscape("Fulcrum: " + scenario_name));
  replaceOnce(page, "<!--FULCRUM:STYLE-->", "<style>\n" + scriptSafe(style) + "\n</style>", template_path);
  replaceOnce(page, "<!--FULCRUM:DATA-->",
              "<script type=\"application/json\" id=\"fulcrum-data\">" + data_text + "</script>", template_path);
  replaceOnce(page, "<!--FULCRUM:MODULES-->", module_text, template_path);
  writeOutputFile(out, page);
  res.path = out;
  res.bytes = page.size();
  return res;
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
