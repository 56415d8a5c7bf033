#include "fulcrum/robots/mesh_path.h"

#include <cstdlib>
#include <sstream>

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

}  // namespace fulcrum::robots
