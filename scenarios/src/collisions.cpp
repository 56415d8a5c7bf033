#include "fulcrum/scenario/collisions.h"

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <map>
#include <numeric>
#include <stdexcept>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include "fulcrum/io/log.h"
#include "fulcrum/robots/mesh_path.h"
#include "fulcrum/robots/urdf_loader.h"
#include "fulcrum/scenario/mesh.h"
#include "fulcrum/scenario/scenario.h"

namespace fulcrum::scenario {

namespace {

namespace fs = std::filesystem;

bool lexLess(const Vec3& a, const Vec3& b) {
  return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
}

// Three points spanning the set's plane (p0 the lexicographically smallest,
// p1 the farthest from it, p2 the farthest from the line p0 p1) and the
// unit normal of that plane; false when the points lie on one line.
struct Plane {
  Vec3 p0 = Vec3::Zero(), n = Vec3::Zero();
  double extent = 0.0;  // |p1 - p0|
};

bool spanPlane(const std::vector<Vec3>& pts, Plane& out) {
  if (pts.size() < 3) return false;
  const Vec3 p0 = *std::min_element(pts.begin(), pts.end(), lexLess);
  Vec3 p1 = p0;
  for (const Vec3& p : pts)
    if ((p - p0).squaredNorm() > (p1 - p0).squaredNorm()) p1 = p;
  const double extent = (p1 - p0).norm();
  if (!(extent > 0.0)) return false;
  const Vec3 u = (p1 - p0) / extent;
  Vec3 best = Vec3::Zero();
  for (const Vec3& p : pts) {
    const Vec3 w = (p - p0) - (p - p0).dot(u) * u;
    if (w.squaredNorm() > best.squaredNorm()) best = w;
  }
  if (!(best.norm() > 1e-9 * extent)) return false;
  out.p0 = p0;
  out.n = u.cross(best / best.norm()).normalized();
  out.extent = extent;
  return true;
}

// The largest distance of a point from the set's plane, relative to its size
// (0 when the points lie on one line or fewer).
double offPlane(const std::vector<Vec3>& pts, Plane* plane = nullptr) {
  Plane pl;
  if (!spanPlane(pts, pl)) return 0.0;
  double d = 0.0;
  for (const Vec3& p : pts) d = std::max(d, std::abs((p - pl.p0).dot(pl.n)));
  if (plane) *plane = pl;
  return d / pl.extent;
}

constexpr double kFlat = 1e-9;
constexpr std::size_t kFixedDirections = 26;  // the diagonals, axes and edge directions lead reductionDirections()  // relative distance below which points count as on one plane

// The reduction's directions: the diagonals, the axes, the edge directions,
// then shells k = 2..6 of primitive integer directions, lexicographic.
const std::vector<Vec3>& reductionDirections() {
  static const std::vector<Vec3> dirs = [] {
    std::vector<Vec3> d;
    for (int a : {-1, 1})
      for (int b : {-1, 1})
        for (int c : {-1, 1}) d.emplace_back(a, b, c);
    for (int k = 0; k < 3; ++k)
      for (int s : {-1, 1}) {
        Vec3 e = Vec3::Zero();
        e[k] = s;
        d.push_back(e);
      }
    for (int a = -1; a <= 1; ++a)
      for (int b = -1; b <= 1; ++b)
        for (int c = -1; c <= 1; ++c)
          if (std::abs(a) + std::abs(b) + std::abs(c) == 2) d.emplace_back(a, b, c);
    for (int k = 2; k <= 6; ++k)
      for (int a = -k; a <= k; ++a)
        for (int b = -k; b <= k; ++b)
          for (int c = -k; c <= k; ++c) {
            if (std::max({std::abs(a), std::abs(b), std::abs(c)}) != k) continue;
            if (std::gcd(std::gcd(std::abs(a), std::abs(b)), std::abs(c)) != 1) continue;
            d.emplace_back(a, b, c);
          }
    return d;
  }();
  return dirs;
}

struct Qhull {
  qhT qh;
  char* err_text = nullptr;
  std::size_t err_size = 0;
  FILE* err = nullptr;
  Qhull() {
    err = open_memstream(&err_text, &err_size);
    qh_zero(&qh, err);
  }
  ~Qhull() {
    qh_freeqhull(&qh, !qh_ALL);
    int curlong = 0, totlong = 0;
    qh_memfreeshort(&qh, &curlong, &totlong);
    if (err) std::fclose(err);
    std::free(err_text);
  }
  std::string errors() {
    if (err) std::fflush(err);
    return err_text ? io::oneLine(std::string(err_text, err_size)) : std::string();
  }
};

}  // namespace

std::vector<Vec3> convexHullVertices(const std::vector<Vec3>& points) {
  for (const Vec3& p : points)
    if (!p.allFinite()) throw std::runtime_error("a vertex is not finite");
  if (points.size() < 4 || offPlane(points) <= kFlat)
    throw std::runtime_error("degenerate: " + std::to_string(points.size()) +
                             " vertices, fewer than 4 points off one plane");
  std::vector<coordT> coords(3 * points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    for (int c = 0; c < 3; ++c) coords[3 * i + c] = points[i][c];
  Qhull q;
  char flags[] = "qhull";
  const int code = qh_new_qhull(&q.qh, 3, static_cast<int>(points.size()), coords.data(), False, flags, nullptr, q.err);
  if (code != 0) throw std::runtime_error("qhull failed: " + q.errors());
  std::vector<Vec3> out;
  qhT* qh = &q.qh;
  vertexT* vertex = nullptr;
  FORALLvertices {
    const int id = qh_pointid(qh, vertex->point);
    if (id >= 0 && static_cast<std::size_t>(id) < points.size()) out.push_back(points[static_cast<std::size_t>(id)]);
  }
  std::sort(out.begin(), out.end(), lexLess);
  out.erase(std::unique(out.begin(), out.end()), out.end());
  if (out.size() < 4) throw std::runtime_error("degenerate: the hull has " + std::to_string(out.size()) + " vertices");
  return out;
}

std::vector<Vec3> reduceHull(const std::vector<Vec3>& hull, int max_vertices) {
  if (max_vertices < 4) throw std::invalid_argument("max_vertices must be at least 4");
  const auto n = static_cast<std::size_t>(max_vertices);
  if (hull.size() <= n) return hull;
  const std::vector<Vec3>& dirs = reductionDirections();
  // Per direction: the hull's extreme vertex (ties: the lexicographically
  // smallest) and its support value, per unit length.
  std::vector<std::size_t> arg(dirs.size());
  std::vector<double> full(dirs.size()), kept_h(dirs.size(), -std::numeric_limits<double>::infinity());
  std::vector<Vec3> unit(dirs.size());
  for (std::size_t k = 0; k < dirs.size(); ++k) unit[k] = dirs[k] / dirs[k].norm();
  for (std::size_t k = 0; k < dirs.size(); ++k) {
    const Vec3& d = unit[k];
    std::size_t best = 0;
    double best_dot = hull[0].dot(d);
    for (std::size_t i = 1; i < hull.size(); ++i) {
      const double x = hull[i].dot(d);
      if (x > best_dot) best = i, best_dot = x;
    }
    arg[k] = best;
    full[k] = best_dot;
  }
  std::vector<char> kept(hull.size(), 0);
  std::vector<std::size_t> order;  // in the order kept
  const auto keep = [&](std::size_t i) {
    kept[i] = 1;
    order.push_back(i);
    for (std::size_t k = 0; k < dirs.size(); ++k) kept_h[k] = std::max(kept_h[k], hull[i].dot(unit[k]));
  };
  // The 26 fixed directions first, then greedily the direction where the
  // kept hull falls shortest of the full one.
  for (std::size_t k = 0; k < kFixedDirections && order.size() < n; ++k)
    if (!kept[arg[k]]) keep(arg[k]);
  while (order.size() < n) {
    std::size_t worst = 0;
    double gap = 0.0;
    for (std::size_t k = 0; k < dirs.size(); ++k)
      if (full[k] - kept_h[k] > gap) worst = k, gap = full[k] - kept_h[k];
    if (!(gap > 0.0)) break;
    keep(arg[worst]);
  }
  std::vector<Vec3> out;
  for (std::size_t i : order) out.push_back(hull[i]);
  Plane pl;
  if (offPlane(out, &pl) <= kFlat) {
    // Flat: the hull vertex farthest from the plane replaces the last kept.
    std::size_t far = 0;
    double far_d = -1.0;
    for (std::size_t i = 0; i < hull.size(); ++i) {
      const double d = std::abs((hull[i] - pl.p0).dot(pl.n));
      if (!kept[i] && d > far_d) far = i, far_d = d;
    }
    if (out.size() == n) out.pop_back();
    out.push_back(hull[far]);
  }
  std::sort(out.begin(), out.end(), lexLess);
  return out;
}

namespace {

struct MeshHull {
  std::size_t raw = 0;  // vertices read
  std::size_t hull = 0;
  std::vector<Vec3> vertices;  // reduced
};

// Why a mesh filename resolves to no regular file: the first candidate is a
// directory (or something else), or none exists.
std::string missingMesh(const std::string& filename, const fs::path& urdf_dir) {
  const std::vector<fs::path> cand = robots::meshCandidates(filename, urdf_dir);
  std::string why = "mesh '" + filename + "' ";
  if (cand.empty()) return why + "names no file (package://PACKAGE/PATH expected)";
  std::error_code ec;
  const std::string first = cand.front().lexically_normal().string();
  if (fs::is_directory(cand.front(), ec)) return why + "is a directory: " + first;
  if (fs::exists(cand.front(), ec)) return why + "is not a regular file: " + first;
  why += "not found: " + first;
  if (cand.size() > 1) why += " and " + std::to_string(cand.size() - 1) + " more places tried";
  return why;
}

const sim::ContactParams& paramsFor(const std::string& link, const CollisionOptions& o) {
  for (const auto& [name, p] : o.link_params)
    if (name == link) return p;
  return o.params;
}

}  // namespace

CollisionGeometry loadCollisionGeometry(const std::string& urdf_text, const std::string& urdf_path, const Model& model,
                                        const CollisionOptions& options) {
  const std::string& src = urdf_path;
  if (options.max_hull_vertices < 4)
    throw ScenarioError(src + ": collisions: max_hull_vertices must be at least 4, got " +
                        std::to_string(options.max_hull_vertices));
  std::vector<robots::LinkCollisions> links;
  try {
    links = robots::loadUrdfCollisions(urdf_text, src);
  } catch (const ModelError& e) {
    throw ScenarioError(e.what());
  }
  const auto hasLink = [&](const std::string& name) {
    return std::any_of(links.begin(), links.end(), [&](const robots::LinkCollisions& l) { return l.link == name; });
  };
  for (const std::string& s : options.skip_links)
    if (!hasLink(s)) throw ScenarioError(src + ": collisions: skip_links names '" + s + "', not a link of the URDF");
  for (std::size_t i = 0; i < options.link_params.size(); ++i) {
    const std::string& s = options.link_params[i].first;
    if (!hasLink(s)) throw ScenarioError(src + ": collisions: link_params names '" + s + "', not a link of the URDF");
    for (std::size_t j = 0; j < i; ++j)
      if (options.link_params[j].first == s) throw ScenarioError(src + ": collisions: link_params names '" + s + "' twice");
  }

  const fs::path urdf_dir = fs::path(urdf_path).parent_path();
  std::map<std::string, MeshHull> hulls;  // resolved path and scale -> hull
  std::vector<std::string> reduced;
  CollisionGeometry out;
  for (const robots::LinkCollisions& link : links) {
    if (link.shapes.empty()) continue;
    if (std::find(options.skip_links.begin(), options.skip_links.end(), link.link) != options.skip_links.end()) continue;
    const int f = model.frameIndex(link.link);
    if (f < 0) throw ScenarioError(src + ": link '" + link.link + "' is not a frame of the model");
    if (model.frames[static_cast<std::size_t>(f)].body < 0) continue;  // welded to the world
    for (const robots::CollisionShape& c : link.shapes) {
      const robots::VisualShape& v = c.shape;
      sim::GeometrySpec g;
      g.name = link.link + "/collision[" + std::to_string(c.index) + "]";
      g.frame = link.link;
      g.placement = v.origin;
      g.params = paramsFor(link.link, options);
      const std::string who = src + ": " + g.name + ": ";
      const auto positive = [&](double x, const char* what) {
        if (!(x > 0.0)) throw ScenarioError(who + what + " must be positive, got " + io::shortest(x));
      };
      switch (v.kind) {
        case robots::VisualShape::Kind::Sphere:
          g.kind = sim::GeometryKind::Sphere;
          g.radius = v.size.x();
          positive(g.radius, "sphere radius");
          break;
        case robots::VisualShape::Kind::Box:
          g.kind = sim::GeometryKind::Box;
          g.size = v.size;
          positive(g.size.x(), "box size x");
          positive(g.size.y(), "box size y");
          positive(g.size.z(), "box size z");
          break;
        case robots::VisualShape::Kind::Cylinder:
          g.kind = sim::GeometryKind::Cylinder;
          g.radius = v.size.x();
          g.length = v.size.y();
          positive(g.radius, "cylinder radius");
          positive(g.length, "cylinder length");
          break;
        case robots::VisualShape::Kind::Mesh: {
          g.kind = sim::GeometryKind::Convex;
          const std::string found = robots::resolveMesh(v.mesh_filename, urdf_dir);
          if (found.empty()) throw ScenarioError(who + missingMesh(v.mesh_filename, urdf_dir));
          const std::string key = found + "|" + io::shortest(v.mesh_scale.x()) + "," + io::shortest(v.mesh_scale.y()) +
                                  "," + io::shortest(v.mesh_scale.z());
          auto it = hulls.find(key);
          if (it == hulls.end()) {
            MeshHull h;
            try {
              const TriangleMesh m = readMesh(found, v.mesh_scale);
              std::vector<Vec3> pts(m.positions.size() / 3);
              for (std::size_t i = 0; i < pts.size(); ++i)
                pts[i] = Vec3(m.positions[3 * i], m.positions[3 * i + 1], m.positions[3 * i + 2]);
              const std::vector<Vec3> hull = convexHullVertices(pts);
              h.raw = pts.size();
              h.hull = hull.size();
              h.vertices = reduceHull(hull, options.max_hull_vertices);
            } catch (const std::exception& e) {
              throw ScenarioError(who + "mesh '" + found + "': " + io::oneLine(e.what()));
            }
            it = hulls.emplace(key, std::move(h)).first;
          }
          g.vertices = it->second.vertices;
          if (it->second.hull > g.vertices.size())
            reduced.push_back(g.name + " (" + std::to_string(it->second.hull) + " -> " + std::to_string(g.vertices.size()) + ")");
          break;
        }
      }
      out.geometries.push_back(std::move(g));
    }
  }
  if (!reduced.empty()) {
    std::string list;
    for (std::size_t i = 0; i < reduced.size() && i < 3; ++i) list += (i ? "; " : "") + reduced[i];
    if (reduced.size() > 3) list += "; and " + std::to_string(reduced.size() - 3) + " more";
    out.warnings.push_back(src + ": " + std::to_string(reduced.size()) + " collision mesh hull" +
                           (reduced.size() > 1 ? "s" : "") + " reduced to at most " +
                           std::to_string(options.max_hull_vertices) + " vertices (an inner approximation): " + list);
  }
  return out;
}

}  // namespace fulcrum::scenario
