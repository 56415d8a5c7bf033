// Frequency responses of the paper's contact-torque loops (Kajita et al., §2).
//
// Servo q = P w_d, compliant contact tau = k_e (q - q_e), and either
//   1DOF: w_d = C (tau_d - tau)              (eqs. 3-5)
//   2DOF: w_d = C_B (tau_d - tau) - C_A tau  (eqs. 8-9)
// so that tau = G1 tau_d - G2 q_e with
//   1DOF: G1 = k_e P C / (1 + k_e P C),        G2 = k_e / (1 + k_e P C)
//   2DOF: G1 = k_e P C_B / (1 + k_e P (C_A + C_B)), G2 = k_e / (1 + k_e P (C_A + C_B))
// G1 + G2/k_e = 1 for any C (eq. 7); for the 2DOF form it equals
// 1 - k_e P C_A / (1 + k_e P (C_A + C_B)) (eq. 10).
#pragma once

#include <string>
#include <vector>

#include "control/transfer_function.h"

namespace fulcrum::control {

struct TorqueLoopGains {
  TransferFunction P = TransferFunction::servo(0.004);  // P = 1 / s(0.004 s + 1)
  TransferFunction C = TransferFunction::constant(0.3); // 1DOF controller
  TransferFunction CA = TransferFunction::constant(0.083);
  TransferFunction CB = TransferFunction::pi(0.25, 8.33);  // (0.25 s + 8.33) / s
};

enum class TorqueController { OneDof, TwoDof };

struct TorqueResponse {
  Complex g1;  // tau / tau_d
  Complex g2;  // -tau / q_e (backdrivability), N m / rad
};

TorqueResponse torqueResponse(TorqueController kind, const TorqueLoopGains& gains, double ke, double hz);

// Log-spaced frequencies from f0 to f1 (n points, inclusive).
std::vector<double> logSpace(double f0, double f1, int n);

// CSV with the header frequency_hz,g1_mag,g1_phase_deg,g2_over_ke_mag,g2_phase_deg.
std::string bodeCsv(TorqueController kind, const TorqueLoopGains& gains, double ke, const std::vector<double>& freqs);

}  // namespace fulcrum::control
