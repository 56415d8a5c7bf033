// The robot's shapes for the page: the URDF's visuals (primitives and
// meshes), and boxes from the inertia where a link has nothing to draw.
#include <algorithm>
#include <cmath>
#include <map>

#include <Eigen/Eigenvalues>

#include "fulcrum/robots/urdf_loader.h"
#include "parts.h"

namespace fulcrum::view::detail {

namespace {

// The uniform box with the link's principal moments and mass, along the
// principal axes (each side clamped to 1 cm - 2 m); null when massless.
json inertiaBox(const robots::LinkVisuals* lv, const std::string& why) {
  if (!lv || !(lv->mass > 0.0)) return nullptr;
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
  return {{"kind", "box"}, {"origin", poseJson(X)}, {"size", {d.x(), d.y(), d.z()}}, {"color", nullptr}, {"fallback", why}};
}

json primitiveShape(const robots::VisualShape& v) {
  json s = {{"origin", poseJson(v.origin)}, {"size", {v.size.x(), v.size.y(), v.size.z()}}};
  s["color"] = v.has_color ? json::array({v.rgba[0], v.rgba[1], v.rgba[2], v.rgba[3]}) : json(nullptr);
  using K = robots::VisualShape::Kind;
  if (v.kind == K::Box) s["kind"] = "box";
  if (v.kind == K::Cylinder) s["kind"] = "cylinder";
  if (v.kind == K::Sphere) s["kind"] = "sphere";
  if (v.kind == K::Mesh) s["kind"] = "mesh";
  return s;
}

// The meshes of the page, each file (and scale) read once.
class MeshTable {
 public:
  MeshTable(json& meshes, fs::path urdf_dir) : meshes_(meshes), urdf_dir_(std::move(urdf_dir)) {}

  // The index in the page's meshes of a visual's mesh; -1 with the reason in `why`.
  int index(const robots::VisualShape& v, std::string& why) {
    const std::string found = resolve(v.mesh_filename);
    if (found.empty()) {
      why = "mesh '" + v.mesh_filename + "' not found";
      return -1;
    }
    const std::string key = found + "|" + fmt(v.mesh_scale.x()) + "," + fmt(v.mesh_scale.y()) + "," + fmt(v.mesh_scale.z());
    if (const auto it = index_.find(key); it != index_.end()) return it->second;
    try {
      const Mesh read = readMesh(found, v.mesh_scale);
      meshes_.push_back(encodeMesh(decimate(read, kMeshGridCells), found, read.indices.size() / 3));
    } catch (const std::exception& e) {
      why = "mesh '" + found + "': " + io::oneLine(e.what());
      return -1;
    }
    return index_.emplace(key, static_cast<int>(meshes_.size()) - 1).first->second;
  }

 private:
  std::string resolve(const std::string& filename) const { return resolveMesh(filename, urdf_dir_); }
  json& meshes_;
  fs::path urdf_dir_;
  std::map<std::string, int> index_;  // resolved path and scale -> index in meshes
};

std::vector<robots::LinkVisuals> readVisuals(const std::string& urdf_bytes, const std::string& model_path) {
  try {
    return robots::loadUrdfVisuals(urdf_bytes, model_path);
  } catch (const ModelError& e) {
    inputError(e.what());
  }
}

// One stderr line for the meshes not drawn (the page lists each), one for the
// links without a visual.
void summarize(Geometry& out, const std::string& model_path, const std::vector<std::string>& mesh_problems,
               const std::vector<std::string>& no_visual) {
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
}

}  // namespace

Geometry robotGeometry(const Model& model, const std::string& urdf_bytes, const std::string& model_path) {
  const std::vector<robots::LinkVisuals> visuals = readVisuals(urdf_bytes, model_path);
  std::map<std::string, const robots::LinkVisuals*> by_link;
  for (const auto& lv : visuals) by_link[lv.link] = &lv;
  Geometry out;
  MeshTable meshes(out.meshes, fs::path(model_path).parent_path());
  std::vector<std::string> no_visual, mesh_problems;
  for (int f = 0; f < static_cast<int>(model.frames.size()); ++f) {
    const Frame& fr = model.frames[static_cast<std::size_t>(f)];
    if (fr.kind != Frame::Kind::Link) continue;
    json link = {{"name", fr.name}, {"shapes", json::array()}};
    const auto it = by_link.find(fr.name);
    const robots::LinkVisuals* lv = it == by_link.end() ? nullptr : it->second;
    bool drawn = false;
    for (const robots::VisualShape& v : lv ? lv->shapes : std::vector<robots::VisualShape>{}) {
      json s = primitiveShape(v);
      if (v.kind == robots::VisualShape::Kind::Mesh) {
        std::string why;
        const int k = meshes.index(v, why);
        if (k < 0) {
          json box = inertiaBox(lv, why);
          mesh_problems.push_back("link '" + fr.name + "': " + why + (box.is_null() ? " (massless: not drawn)" : " (a box from its inertia)"));
          if (!box.is_null()) {
            link["shapes"].push_back(box);
            drawn = true;
          }
          continue;
        }
        s["mesh"] = k;
      }
      link["shapes"].push_back(s);
      drawn = true;
    }
    if (!drawn && (!lv || lv->shapes.empty())) {
      json box = inertiaBox(lv, "no <visual>");
      if (!box.is_null()) {
        link["shapes"].push_back(box);
        no_visual.push_back(fr.name);
      }
    }
    out.links.push_back(link);
    out.link_frames.push_back(f);
  }
  summarize(out, model_path, mesh_problems, no_visual);
  return out;
}

}  // namespace fulcrum::view::detail
