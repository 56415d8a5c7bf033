// The steps of writeView (view.cpp), each in its own file: encoding
// (encode.cpp), meshes (meshes.cpp), the robot's shapes (geometry.cpp), the
// signals and plots (signals.cpp).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fulcrum/engine/model.h"
#include "fulcrum/io/log.h"
#include "fulcrum/robots/mesh_path.h"
#include "fulcrum/scenario/mesh.h"
#include "fulcrum/sim/contact.h"
#include "fulcrum/view/view.h"

namespace fulcrum::view::detail {

using nlohmann::json;
namespace fs = std::filesystem;

[[noreturn]] void inputError(const std::string& what);
[[noreturn]] void usageError(const std::string& what);

// ---- encode.cpp ----
std::string base64(const void* data, std::size_t n);
template <class T>
std::string b64(const std::vector<T>& v) {
  return base64(v.data(), v.size() * sizeof(T));
}
void pushPose(std::vector<float>& out, const Transform& X);
json poseJson(const Transform& X);
std::string htmlEscape(const std::string& s);
void replaceAll(std::string& s, const std::string& from, const std::string& to);
// Text placed inside <script> or <style>: "</script" and "<!--" escaped.
std::string scriptSafe(std::string s);
// Reads a whole file; ViewError "<path>: cannot read <what>" otherwise.
std::string readText(const std::string& path, const std::string& what);
// Shortest round-trip text of x.
std::string fmt(double x);

// ---- meshes.cpp ----
// Mesh paths resolved by robots::resolveMesh (robots/mesh_path.h), files read
// by scenario::readMesh (scenario/mesh.h): one resolver and one reader for the
// page and the collision hulls.
using Mesh = scenario::TriangleMesh;
using robots::resolveMesh;
using scenario::readMesh;
// Vertex clustering: vertices merged on a grid of `cells` cells along the
// longest side, degenerate and repeated triangles dropped.
Mesh decimate(const Mesh& m, int cells);
// The mesh as the page reads it: positions quantised to Uint16 over the
// bounding box, indices as Uint16 (fewer than 65536 vertices) or Uint32.
json encodeMesh(const Mesh& m, const std::string& source, std::size_t triangles_read);

// ---- geometry.cpp ----
// The links as the page draws them: per link frame of the model (model order)
// its shapes from the URDF's visuals, meshes read, and boxes from the inertia
// where a link has no drawable visual.
struct Geometry {
  json links = json::array(), meshes = json::array();
  std::vector<int> link_frames;            // model frame of each entry of links
  std::vector<std::string> warnings;       // one line per kind of problem
  std::vector<std::string> page_warnings;  // each mesh problem, for the page
};
Geometry robotGeometry(const Model& model, const std::string& urdf_bytes, const std::string& model_path);

// ---- signals.cpp ----
struct Table {
  std::string source;
  std::vector<std::string> names;
  std::vector<std::vector<double>> cols;  // one per name
  int index(const std::string& n) const;
};
Table readCsv(const std::string& path);
struct PlotSpec {
  std::string title;
  std::vector<std::string> series;
};
// --signals (one plot), else torque, ZMP, CoG and angular momentum from
// signals.csv, else (no signals.csv) F/T torques, ZMPs and the base from the log.
std::vector<PlotSpec> choosePlots(const std::string& signals, const Table* csv, const io::LogReader& log,
                                  const std::vector<sim::Sole>& soles);
// Each plot's samples (Float32, at most kMaxPlotRate per second).
json plotData(const std::vector<PlotSpec>& plots, const Table* csv, const io::LogReader& log);

}  // namespace fulcrum::view::detail
