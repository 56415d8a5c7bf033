#include "control/torque_analysis.h"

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

std::vector<double> logSpace(double f0, double f1, int n) {
  if (!(f0 > 0.0) || !(f1 > f0) || n < 2) throw std::invalid_argument("logSpace: need 0 < f0 < f1 and n >= 2");
  std::vector<double> f(n);
  const double a = std::log10(f0), b = std::log10(f1);
  for (int k = 0; k < n; ++k) f[k] = std::pow(10.0, a + (b - a) * k / (n - 1));
  return f;
}

std::string bodeCsv(TorqueController kind, const TorqueLoopGains& gains, double ke, const std::vector<double>& freqs) {
  std::string out = "frequency_hz,g1_mag,g1_phase_deg,g2_over_ke_mag,g2_phase_deg\n";
  char line[256];
  for (double f : freqs) {
    const TorqueResponse r = torqueResponse(kind, gains, ke, f);
    std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g,%.17g,%.17g\n", f, std::abs(r.g1),
                  std::arg(r.g1) * 180.0 / M_PI, std::abs(r.g2) / ke, std::arg(r.g2) * 180.0 / M_PI);
    out += line;
  }
  return out;
}

}  // namespace fulcrum::control
