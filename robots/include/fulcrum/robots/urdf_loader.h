// URDF loading (the only place that includes urdfdom).
//
// Every link becomes a frame; fixed joints are welded; mimic joints load as
// independent joints (a warning is reported); links without <inertial> are
// massless; unknown extension elements are ignored. Inertias follow the
// inertia policy (docs/conventions.md, "Inertia policy"): repairable defects
// load with a warning. Errors throw fulcrum::ModelError with a message that
// starts with the file name; warnings start with it too.
#pragma once

#include <string>
#include <vector>

#include "fulcrum/engine/model.h"

namespace fulcrum::robots {

struct UrdfOptions {
  bool floating = false;  // add a free-flyer joint at the root link
  // Inertia policy (fulcrum::InertiaPolicy):
  bool strict_inertia = false;     // every inertia / massless-joint warning is an error
  bool balance_inertia = false;    // triangle violations: principal moments -> their mean (MuJoCo)
  bool weld_massless = false;      // joints that move no inertia are welded (fixed)
  double massless_armature = 0.0;  // > 0: such joints get this armature instead

  // The same four fields as the engine's InertiaPolicy, both ways.
  InertiaPolicy inertiaPolicy() const { return {strict_inertia, balance_inertia, weld_massless, massless_armature}; }
  static UrdfOptions with(bool floating, const InertiaPolicy& p) {
    return {floating, p.strict_inertia, p.balance_inertia, p.weld_massless, p.massless_armature};
  }
};

struct UrdfResult {
  Model model;
  std::vector<std::string> warnings;  // e.g. mimic joints loaded as independent, repaired inertias
};

// Loads a URDF file. Throws ModelError("<path>: <what is wrong>").
UrdfResult loadUrdfFile(const std::string& path, const UrdfOptions& options = {});

// Loads URDF text; `source_name` is used in error messages.
UrdfResult loadUrdfString(const std::string& xml, const std::string& source_name,
                          const UrdfOptions& options = {});

// Convenience: the model only (warnings are dropped).
inline Model loadUrdf(const std::string& path, bool floating = false) {
  return loadUrdfFile(path, UrdfOptions{floating}).model;
}

}  // namespace fulcrum::robots

namespace fulcrum::robots {

// One <visual> of a link, as written in the URDF (for viewers: fulcrum view).
struct VisualShape {
  enum class Kind { Box, Cylinder, Sphere, Mesh };
  Kind kind = Kind::Box;
  Transform origin;               // the visual's frame in the link frame
  Vec3 size = Vec3::Zero();       // box: full extents; cylinder: (radius, length, 0) along z; sphere: (radius, 0, 0)
  std::string mesh_filename;      // mesh: the filename attribute as written (package://, file:// or relative)
  Vec3 mesh_scale = Vec3::Ones();
  bool has_color = false;         // a <material> with a <color> (inline or by name)
  double rgba[4] = {0.7, 0.7, 0.7, 1.0};
};

// A link's visuals and its <inertial> as written (a viewer draws a box from
// the inertia when a link has no visual, or its mesh cannot be read).
struct LinkVisuals {
  std::string link;
  std::vector<VisualShape> shapes;   // file order
  double mass = 0.0;                 // 0 without <inertial>
  Transform inertial_frame;          // <inertial><origin> in the link frame
  Mat3 inertia = Mat3::Zero();       // about the CoM, in the inertial frame
};

// Every link of the URDF (by name) with its <visual> elements. The text must
// be a URDF that loadUrdfString accepts. Throws ModelError("<source>: ...").
std::vector<LinkVisuals> loadUrdfVisuals(const std::string& xml, const std::string& source_name);

// One <collision> of a link: its shape as written (VisualShape: kind, origin,
// size, mesh filename and scale; the colour fields unused) and its position
// among the link's <collision> elements (from 0, counting every element).
struct CollisionShape {
  int index = 0;
  VisualShape shape;
};

struct LinkCollisions {
  std::string link;
  std::vector<CollisionShape> shapes;  // file order
};

// Every link of the URDF (by name) with its <collision> elements. The text must
// be a URDF that loadUrdfString accepts. Throws ModelError("<source>: ...") for
// an origin or a size that is not finite.
std::vector<LinkCollisions> loadUrdfCollisions(const std::string& xml, const std::string& source_name);

}  // namespace fulcrum::robots
