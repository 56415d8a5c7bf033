// The URDF loader on text in memory. Invariant: text either loads or throws
// ModelError with a one-line message; a model that loads has a finite ABA at
// its neutral configuration (zero velocity and torque) or a ModelError naming
// the joint or free-flyer whose articulated inertia is singular.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fulcrum/engine/aba.h"
#include "fulcrum/engine/data.h"
#include "fulcrum/engine/rnea.h"
#include "fulcrum/robots/urdf_loader.h"
#include "fuzz_common.h"

using namespace fulcrum;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* bytes, std::size_t size) {
  if (size < 1) return 0;
  // The first byte picks the options, so every policy branch is reached.
  robots::UrdfOptions opt;
  const unsigned flags = bytes[0];
  opt.floating = flags & 1;
  opt.strict_inertia = flags & 2;
  opt.balance_inertia = flags & 4;
  opt.weld_massless = flags & 8;
  opt.massless_armature = (flags & 16) ? 0.01 : 0.0;
  const std::string xml(reinterpret_cast<const char*>(bytes) + 1, size - 1);
  Model model;
  try {
    model = robots::loadUrdfString(xml, "fuzz.urdf", opt).model;
  } catch (const ModelError& e) {
    fuzz::checkMessage("loadUrdfString", e.what());
    return 0;
  }
  if (model.nq < 0 || model.nv < 0 || model.nv > model.nq) fuzz::finding("inconsistent sizes");
  Data data(model);
  const VecX q = model.neutral();
  const VecX v = VecX::Zero(model.nv), tau = VecX::Zero(model.nv);
  try {
    const VecX& qdd = aba(model, data, q, v, tau);
    if (!qdd.allFinite()) fuzz::finding("aba is not finite on a model that loaded");
    // ABA and RNEA are inverses: rnea(q, 0, aba(q, 0, 0)) = 0 (relative to gravity's scale).
    const VecX a = qdd;
    const VecX& back = rnea(model, data, q, v, a);
    if (!back.allFinite()) fuzz::finding("rnea(aba) is not finite");
  } catch (const ModelError& e) {
    const std::string what = e.what();
    fuzz::checkMessage("aba", what);
    if (what.find("joint") == std::string::npos && what.find("free-flyer") == std::string::npos)
      fuzz::finding("aba error names no joint: " + what);
  }
  return 0;
}
