// A URDF mesh file's triangles, read by assimp: the one reader for the
// viewer's page (fulcrum::view) and the collision hulls (collisions.h).
// Where a <mesh filename> points: robots::resolveMesh (robots/mesh_path.h).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "fulcrum/engine/spatial.h"

namespace fulcrum::scenario {

struct TriangleMesh {
  std::vector<float> positions;        // x y z per vertex (scaled)
  std::vector<std::uint32_t> indices;  // three per triangle
};

// Any format assimp reads (STL, OBJ, DAE, ...), scaled; the scene's node
// transforms applied, every triangle of every mesh in one (as ROS's RViz reads
// COLLADA: the <unit> is applied, the <up_axis> is not; identical vertices
// joined, points and lines dropped). Throws std::runtime_error with assimp's
// reason (one line), for a non-finite vertex and for a file without triangles.
TriangleMesh readMesh(const std::string& path, const Vec3& scale);

}  // namespace fulcrum::scenario
