// URDF meshes: where a <mesh filename> points and what the file holds. One
// resolver and one reader for everything that opens a URDF's meshes (the
// viewer's page, the collision hulls of scenario::loadCollisionGeometry).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "fulcrum/engine/spatial.h"

namespace fulcrum::robots {

// Where a URDF mesh filename points, in the order tried: package://PKG/REST
// against the URDF's folder and its parents (a folder named PKG, or holding
// PKG/) and each ROS_PACKAGE_PATH entry; file://ABS; a relative path against
// the URDF's folder. Empty for a package:// name without a '/'.
std::vector<std::filesystem::path> meshCandidates(const std::string& filename, const std::filesystem::path& urdf_dir);

// The first candidate that is a regular file, lexically normalised; "" when none is.
std::string resolveMesh(const std::string& filename, const std::filesystem::path& urdf_dir);

struct TriangleMesh {
  std::vector<float> positions;  // x y z per vertex (scaled)
  std::vector<std::uint32_t> indices;  // three per triangle
};

// Any format assimp reads (STL, OBJ, DAE, ...), scaled; the scene's node
// transforms applied, every triangle of every mesh in one (as ROS's RViz reads
// COLLADA: the <unit> is applied, the <up_axis> is not; identical vertices
// joined, points and lines dropped). Throws std::runtime_error with assimp's
// reason (one line), for a non-finite vertex and for a file without triangles.
TriangleMesh readMesh(const std::string& path, const Vec3& scale);

}  // namespace fulcrum::robots
