// URDF meshes: where a <mesh filename> points. The one resolver for
// everything that opens a URDF's meshes (the viewer's page, the collision
// hulls of scenario::loadCollisionGeometry); scenario::readMesh reads them.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace fulcrum::robots {

// Where a URDF mesh filename points, in the order tried: package://PKG/REST
// against the URDF's folder and its parents (a folder named PKG, or holding
// PKG/) and each ROS_PACKAGE_PATH entry; file://ABS; a relative path against
// the URDF's folder. Empty for a package:// name without a '/'.
std::vector<std::filesystem::path> meshCandidates(const std::string& filename, const std::filesystem::path& urdf_dir);

// The first candidate that is a regular file, lexically normalised; "" when none is.
std::string resolveMesh(const std::string& filename, const std::filesystem::path& urdf_dir);

}  // namespace fulcrum::robots
