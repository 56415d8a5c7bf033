// Fulcrum's whole public C++ API in one header (docs/embedding.md). Each
// library is a CMake target; its C++ namespace and headers:
//   target fulcrum::engine    namespace fulcrum           <fulcrum/engine/...>: spatial algebra,
//                             Model/Data, kinematics, RNEA, CRBA, ABA, centroidal momentum,
//                             the controller boundary (robot_io.h)
//   target fulcrum::sim       namespace fulcrum::sim      <fulcrum/sim/...>: the World, grounds,
//                             sole contact, actuators, sensors
//   target fulcrum::io        namespace fulcrum::io       <fulcrum/io/...>: logs, checkpoints,
//                             atomic file writing
//   target fulcrum::robots    namespace fulcrum::robots   <fulcrum/robots/...>: URDF loading
//   target fulcrum::control   namespace fulcrum::control  <fulcrum/control/...>: the paper's
//                             contact-torque and balance controllers
//   target fulcrum::scenario  namespace fulcrum::scenario <fulcrum/scenario/...>: YAML scenarios
//                             and their runner
// Link fulcrum::scenario (it brings the others), or only the libraries used
// with their own headers. The C API is <fulcrum/fulcrum.h> (target fulcrum::c).
#pragma once

#include "fulcrum/version.h"
#include "fulcrum/engine/engine.h"
#include "fulcrum/sim/contact.h"
#include "fulcrum/sim/ground.h"
#include "fulcrum/sim/world.h"
#include "fulcrum/io/log.h"
#include "fulcrum/robots/urdf_loader.h"
#include "fulcrum/control/balance.h"
#include "fulcrum/control/balance_controller.h"
#include "fulcrum/control/momentum_estimator.h"
#include "fulcrum/control/torque_analysis.h"
#include "fulcrum/control/torque_controller.h"
#include "fulcrum/control/trajectory.h"
#include "fulcrum/control/transfer_function.h"
#include "fulcrum/scenario/scenario.h"
#include "fulcrum/scenario/torque_rig.h"
