// The paper's contact-torque controllers, discrete-time (Tustin) at the
// controller rate, one per ankle axis:
//   1DOF: w_d = C (tau_d - tau)
//   2DOF: w_d = C_B (tau_d - tau) - C_A tau
// tau is the measured contact torque (from the ankle force/torque sensor), w_d
// the velocity command of the geared servo. The output is limited to the servo's
// velocity limit; the integrating part stops at the limit (back-calculation
// anti-windup, see DiscreteSystem).
#pragma once

#include <vector>

#include "fulcrum/control/torque_analysis.h"
#include "fulcrum/control/transfer_function.h"

namespace fulcrum::control {

class ContactTorqueController {
 public:
  ContactTorqueController() = default;
  // h: sample time [s]; omega_limit: |w_d| bound [rad/s] (infinite: no bound).
  ContactTorqueController(TorqueController kind, const TorqueLoopGains& gains, double h, double omega_limit);

  // One controller sample: returns w_d.
  double update(double tau_desired, double tau_measured);
  void reset();

  TorqueController kind() const { return kind_; }
  // State for checkpoints: [C or C_B state..., C_A state...], stateSize()
  // doubles. saveState writes them at out and returns the end; restoreState
  // reads them from in and returns the end. Neither allocates.
  std::size_t stateSize() const { return c_.state().size() + ca_.state().size(); }
  double* saveState(double* out) const;
  const double* restoreState(const double* in);

 private:
  TorqueController kind_ = TorqueController::TwoDof;
  DiscreteSystem c_;   // C (1DOF) or C_B (2DOF)
  DiscreteSystem ca_;  // C_A (2DOF)
  double limit_ = 1e300;
};

}  // namespace fulcrum::control
