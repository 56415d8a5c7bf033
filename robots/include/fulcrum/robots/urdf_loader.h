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
