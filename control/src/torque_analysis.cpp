#include "fulcrum/control/torque_analysis.h"

#include "fulcrum/engine/numbers.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace fulcrum::control {

TorqueResponse torqueResponse(TorqueController kind, const TorqueLoopGains& g, double ke, double hz) {
  const Complex s(0.0, 2.0 * M_PI * hz);
  const Complex P = g.P(s);
  TorqueResponse r;
  if (kind == TorqueController::OneDof) {
    const Complex L = ke * P * g.C(s);
    r.g1 = L / (1.0 + L);
    r.g2 = ke / (1.0 + L);
  } else {
    const Complex CB = g.CB(s);
    const Complex den = 1.0 + ke * P * (g.CA(s) + CB);
    r.g1 = ke * P * CB / den;
    r.g2 = ke / den;
  }
  return r;
}

TorqueResponse torqueResponse(TorqueController kind, const TorqueLoopGains& g, const TorquePlant& pl, double hz) {
  const double w = 2.0 * M_PI * hz;
  const Complex s(0.0, w);
  // Controllers: continuous, or Tustin at h (exact at the warped frequency) with the hold's delay.
  Complex sc = s, hold = 1.0;
  if (pl.sample_time > 0.0) {
    const double h = pl.sample_time;
    sc = Complex(0.0, 2.0 / h * std::tan(0.5 * w * h));
    hold = std::exp(Complex(0.0, -w * (0.5 * h + pl.delay)));
  } else if (pl.delay > 0.0) {
    hold = std::exp(Complex(0.0, -w * pl.delay));
  }
  const Complex P = g.P(s);
  const Complex E = pl.ke + pl.de * s;
  const Complex backdrive = pl.servo_gain > 0.0 ? Complex(1.0 / pl.servo_gain) : Complex(0.0);
  Complex CB, CA;
  if (kind == TorqueController::OneDof) {
    CB = g.C(sc) * hold;
    CA = 0.0;
  } else {
    CB = g.CB(sc) * hold;
    CA = g.CA(sc) * hold;
  }
  // tau = E (q - q_e), q = P (CB (tau_d - tau) - CA tau - tau / K).
  const Complex den = 1.0 + E * P * (CA + CB + backdrive);
  TorqueResponse r;
  r.g1 = E * P * CB / den;
  r.g2 = E / den;
  return r;
}

std::vector<double> logSpace(double f0, double f1, int n) {
  if (!(f0 > 0.0) || !(f1 > f0) || n < 2) throw std::invalid_argument("logSpace: need 0 < f0 < f1 and n >= 2");
  std::vector<double> f(n);
  const double a = std::log10(f0), b = std::log10(f1);
  for (int k = 0; k < n; ++k) f[k] = std::pow(10.0, a + (b - a) * k / (n - 1));
  return f;
}

std::string bodeCsv(TorqueController kind, const TorqueLoopGains& gains, double ke, const std::vector<double>& freqs) {
  std::string out = "frequency_hz,g1_mag,g1_phase_deg,g2_over_ke_mag,g2_phase_deg\n";
  for (double f : freqs) {
    const TorqueResponse r = torqueResponse(kind, gains, ke, f);
    out += formatGeneral(f, 17);
    for (double v : {std::abs(r.g1), std::arg(r.g1) * 180.0 / M_PI, std::abs(r.g2) / ke, std::arg(r.g2) * 180.0 / M_PI})
      out += "," + formatGeneral(v, 17);
    out += "\n";
  }
  return out;
}

}  // namespace fulcrum::control
