#include "fulcrum/robots/mesh.h"

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

namespace fulcrum::robots {

namespace fs = std::filesystem;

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

std::string resolveMesh(const std::string& filename, const fs::path& urdf_dir) {
  std::error_code ec;
  for (const fs::path& c : meshCandidates(filename, urdf_dir))
    if (fs::is_regular_file(c, ec)) return c.lexically_normal().string();
  return "";
}

namespace {

// As io::oneLine: line breaks and tabs to spaces, runs of spaces to one.
std::string oneLine(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
    if (c == ' ' && (out.empty() || out.back() == ' ')) continue;
    out.push_back(c);
  }
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

}  // namespace

TriangleMesh readMesh(const std::string& path, const Vec3& scale) {
  Assimp::Importer importer;
  // As ROS's RViz reads COLLADA: the <unit> is applied, the <up_axis> is not
  // (URDF meshes are in the link's frame).
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_PreTransformVertices |
                aiProcess_SortByPType | aiProcess_FindInvalidData);
  if (!scene) throw std::runtime_error(oneLine(importer.GetErrorString()));
  TriangleMesh m;
  for (unsigned k = 0; k < scene->mNumMeshes; ++k) {
    const aiMesh* am = scene->mMeshes[k];
    if (!(am->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
    const auto base = static_cast<std::uint32_t>(m.positions.size() / 3);
    for (unsigned v = 0; v < am->mNumVertices; ++v) {
      const aiVector3D& p = am->mVertices[v];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        throw std::runtime_error("vertex " + std::to_string(v) + " is not finite");
      m.positions.push_back(static_cast<float>(p.x * scale.x()));
      m.positions.push_back(static_cast<float>(p.y * scale.y()));
      m.positions.push_back(static_cast<float>(p.z * scale.z()));
    }
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      const aiFace& face = am->mFaces[f];
      if (face.mNumIndices != 3) continue;
      for (int c = 0; c < 3; ++c) m.indices.push_back(base + face.mIndices[c]);
    }
  }
  if (m.indices.empty()) throw std::runtime_error("no triangles");
  return m;
}

}  // namespace fulcrum::robots
