#include "fulcrum/scenario/mesh.h"

#include <cmath>
#include <stdexcept>

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "fulcrum/io/log.h"

namespace fulcrum::scenario {

TriangleMesh readMesh(const std::string& path, const Vec3& scale) {
  Assimp::Importer importer;
  // As ROS's RViz reads COLLADA: the <unit> is applied, the <up_axis> is not
  // (URDF meshes are in the link's frame).
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_PreTransformVertices |
                aiProcess_SortByPType | aiProcess_FindInvalidData);
  if (!scene) throw std::runtime_error(io::oneLine(importer.GetErrorString()));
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

}  // namespace fulcrum::scenario
