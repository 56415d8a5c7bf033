// The paper's whole balance loop as a simulation controller (§2 and §3):
//
//   sensors --MomentumEstimator--> L, r_G about the support point
//           --eq. 12 (BalanceGains)--> desired moment on the robot tau^d
//           --per support foot and ankle axis--> contact-torque controller
//             (1DOF or 2DOF, on the sole's force/torque reading)
//           --> velocity command w_d of that ankle's geared servo.
//
// Only the support ankles balance. Every other actuator is left to the motion
// source (their commands are left as they are).
//
// Conventions (docs/control.md, "The balance loop"):
// - tau^d from eq. 12 is the moment of the ground on the robot about the support
//   point, world axes (eq. 11's tau). The contact torque a foot controls is the
//   moment the sole exerts on the ground about its centre, in sole axes (what
//   the foot's sensor reads, moved to the sole centre): -tau^d, split equally
//   between the support feet, rotated into each sole's axes.
// - Support point: the mean of the support soles' centres; L and r_G are about it.
// - An ankle joint turns its sole about the sole's x (roll) or y (pitch) axis;
//   its servo command is sigma w_d with sigma = +-1 chosen at construction so
//   that a positive w_d raises the controlled contact torque: sigma = sign(c) when
//   the foot is on the joint's child side, -sign(c) when on its parent side, with c
//   the joint axis along the sole axis at the neutral pose.
#pragma once

#include <string>
#include <vector>

#include "fulcrum/control/balance.h"
#include "fulcrum/control/momentum_estimator.h"
#include "fulcrum/control/torque_analysis.h"
#include "fulcrum/control/torque_controller.h"
#include "fulcrum/engine/robot_io.h"

namespace fulcrum::control {

struct SupportFoot {
  std::string sole;          // sole name (RobotInterface::soles)
  std::string pitch_joint;   // joint turning the sole about its y axis ("": none)
  std::string roll_joint;    // joint turning the sole about its x axis ("": none)
};

// A piecewise-constant extra desired moment on the robot (world axes), from time t on.
struct TorqueOffset {
  double t = 0.0;
  Vec3 tau = Vec3::Zero();
};

struct BalanceControllerConfig {
  std::vector<SupportFoot> support;
  bool balance = true;             // eq. 12 on; off: tau^d is the offsets alone
  bool pitch = true, roll = true;  // axes balanced (the other one gets tau^d = 0 torque control)
  BalanceGains gains;
  TorqueController kind = TorqueController::TwoDof;
  TorqueLoopGains loop;            // C, C_A, C_B (P is only used by the analysis)
  double omega_limit = 0.0;        // |w_d| bound [rad/s]; 0: the joint's velocity limit
  std::vector<TorqueOffset> offsets;  // sorted by time
};

// What the controller saw and decided at its last update (for logs and tests).
struct BalanceSnapshot {
  double t = 0.0;
  BalanceState state;              // L and r_G about the support point (estimated)
  Vec3 tau_desired = Vec3::Zero(); // desired moment on the robot, world axes
  // Per support foot, in sole axes: desired and measured moment of the sole on the ground.
  std::vector<Vec3> foot_tau_desired, foot_tau_measured;
  std::vector<Vec3> foot_omega;    // w_d per foot: (roll, pitch, 0)
};

class BalanceController : public Controller {
 public:
  // Resolves soles, sensors, joints and actuators against the robot (whose model
  // must have a floating base). Throws ModelError naming the sole or joint:
  // unknown, no velocity-mode actuator, an axis that does not turn the sole.
  // The model must outlive the controller.
  BalanceController(const Model& model, const RobotInterface& robot, const BalanceControllerConfig& config);

  void update(const SensorReadings& sensors, Commands& commands) override;
  std::size_t stateSize() const override;
  void saveState(double* out) const override;
  void restoreState(const double* in) override;

  const BalanceSnapshot& last() const { return last_; }
  const BalanceControllerConfig& config() const { return config_; }
  // Per support foot: the servo sign sigma for (roll, pitch) (0: no joint).
  const std::vector<Vec3>& signs() const { return sign_; }

 private:
  struct Foot {
    int sole = -1;
    int sole_frame = -1;            // model frame the sole is attached to
    Transform sole_in_frame;        // sole placement in that frame
    Transform sensor_in_sole;       // sensor frame in the sole frame
    int act[2] = {-1, -1};          // actuator index for roll (x), pitch (y)
    double sigma[2] = {0.0, 0.0};
    ContactTorqueController ctrl[2];
  };

  BalanceControllerConfig config_;
  MomentumEstimator estimator_;
  std::vector<Foot> feet_;
  std::vector<Vec3> sign_;
  std::vector<Transform> sole_pose_;  // per foot, this update (estimator's coordinates)
  BalanceSnapshot last_;
};

}  // namespace fulcrum::control
