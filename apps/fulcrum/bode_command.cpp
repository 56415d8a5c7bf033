#include "fulcrum/bode_command.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "control/torque_analysis.h"
#include "fulcrum/common.h"

namespace fulcrum::cli {

namespace {

using control::TorqueController;
using control::TorqueLoopGains;

control::TransferFunction parseTf(const std::string& text, const std::string& option) {
  try {
    return control::parseTransferFunction(text);
  } catch (const std::invalid_argument& e) {
    throw UsageError(option + " " + text + ": " + e.what());
  }
}

std::vector<double> parseFreqs(const std::string& text) {
  std::vector<double> f;
  try {
    f = control::parseNumberList(text, "--freqs");
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  for (double x : f)
    if (x <= 0.0) throw UsageError("--freqs: " + fmt(x) + " is not a positive frequency");
  return f;
}

// Writes text to path atomically (temporary file, then rename).
void writeAtomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(path + ": cannot write file");
    out << text;
    out.flush();
    if (!out) throw InputError(path + ": write failed");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw InputError(path + ": cannot rename the finished file into place");
  }
}

// Log-log plot of |G1| and |G2/k_e| for both controllers (2DOF solid, 1DOF dotted).
std::string svgPlot(const TorqueLoopGains& g, double ke) {
  const std::vector<double> f = control::logSpace(0.1, 100.0, 241);
  const double W = 720, H = 480, x0 = 70, y0 = 20, pw = 620, ph = 400;
  const double fmin = -1, fmax = 2, mmin = -3, mmax = 1;  // log10 ranges
  auto X = [&](double hz) { return x0 + (std::log10(hz) - fmin) / (fmax - fmin) * pw; };
  auto Y = [&](double m) {
    const double l = std::log10(std::max(m, 1e-12));
    return y0 + (mmax - std::min(std::max(l, mmin), mmax)) / (mmax - mmin) * ph;
  };
  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  s << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  for (int e = static_cast<int>(fmin); e <= static_cast<int>(fmax); ++e) {
    for (int k = 1; k <= 9; ++k) {
      const double hz = k * std::pow(10.0, e);
      if (hz > 100.0 + 1e-9) break;
      s << "<line x1=\"" << X(hz) << "\" y1=\"" << y0 << "\" x2=\"" << X(hz) << "\" y2=\"" << y0 + ph
        << "\" stroke=\"#ddd\"/>\n";
    }
    s << "<text x=\"" << X(std::pow(10.0, e)) - 10 << "\" y=\"" << y0 + ph + 16 << "\">" << std::pow(10.0, e) << "</text>\n";
  }
  for (int e = static_cast<int>(mmin); e <= static_cast<int>(mmax); ++e) {
    s << "<line x1=\"" << x0 << "\" y1=\"" << Y(std::pow(10.0, e)) << "\" x2=\"" << x0 + pw << "\" y2=\""
      << Y(std::pow(10.0, e)) << "\" stroke=\"#ddd\"/>\n";
    s << "<text x=\"" << x0 - 40 << "\" y=\"" << Y(std::pow(10.0, e)) + 4 << "\">1e" << e << "</text>\n";
  }
  s << "<rect x=\"" << x0 << "\" y=\"" << y0 << "\" width=\"" << pw << "\" height=\"" << ph
    << "\" fill=\"none\" stroke=\"black\"/>\n";
  s << "<text x=\"" << x0 + pw / 2 - 50 << "\" y=\"" << H - 8 << "\">frequency [Hz]</text>\n";
  struct Curve {
    TorqueController kind;
    bool g2;
    const char* color;
    const char* dash;
    const char* label;
  };
  const Curve curves[] = {{TorqueController::TwoDof, false, "#1f77b4", "", "G1 2DOF"},
                          {TorqueController::TwoDof, true, "#d62728", "", "G2/ke 2DOF"},
                          {TorqueController::OneDof, false, "#1f77b4", "4,4", "G1 1DOF"},
                          {TorqueController::OneDof, true, "#d62728", "4,4", "G2/ke 1DOF"}};
  int row = 0;
  for (const Curve& c : curves) {
    s << "<polyline fill=\"none\" stroke=\"" << c.color << "\" stroke-width=\"2\"";
    if (*c.dash) s << " stroke-dasharray=\"" << c.dash << "\"";
    s << " points=\"";
    for (double hz : f) {
      const auto r = control::torqueResponse(c.kind, g, ke, hz);
      const double m = c.g2 ? std::abs(r.g2) / ke : std::abs(r.g1);
      s << X(hz) << "," << Y(m) << " ";
    }
    s << "\"/>\n";
    const double ly = y0 + 20 + 18 * row++;
    s << "<line x1=\"" << x0 + 10 << "\" y1=\"" << ly << "\" x2=\"" << x0 + 40 << "\" y2=\"" << ly << "\" stroke=\""
      << c.color << "\" stroke-width=\"2\"" << (*c.dash ? std::string(" stroke-dasharray=\"") + c.dash + "\"" : "")
      << "/>\n<text x=\"" << x0 + 46 << "\" y=\"" << ly + 4 << "\">" << c.label << "</text>\n";
  }
  s << "<text x=\"" << x0 + pw - 260 << "\" y=\"" << y0 + 16 << "\">P = " << g.P.str() << ", k_e = " << ke
    << " N m/rad</text>\n</svg>\n";
  return s.str();
}

}  // namespace

BodeCommand::BodeCommand(CLI::App& app) {
  cmd_ = app.add_subcommand("bode", "Frequency response G1 = tau/tau_d and G2 = -tau/q_e of the contact-torque loop "
                                    "(paper Figs. 5 and 7) as CSV.");
  cmd_->add_option("--controller", controller_, "1dof or 2dof")->required()->check(CLI::IsMember({"1dof", "2dof"}));
  cmd_->add_option("--ke", ke_, "Contact stiffness k_e [N m/rad]")->required();
  cmd_->add_option("--freqs", freqs_, "Comma-separated frequencies [Hz] (default: 61 log-spaced, 0.1-100 Hz)");
  cmd_->add_option("--servo-time-constant", servo_T_, "T of P = 1/s(Ts+1) [s] (default 0.004)");
  cmd_->add_option("--C", c_, "1DOF controller C: a number, pi:kp,ki or num:...;den:... (default 0.3)");
  cmd_->add_option("--CA", ca_, "2DOF feedback C_A (default 0.083)");
  cmd_->add_option("--CB", cb_, "2DOF controller C_B (default pi:0.25,8.33 = (0.25 s + 8.33)/s)");
  cmd_->add_option("-o,--output", output_, "Write the CSV here instead of standard output");
  cmd_->add_option("--plot", plot_, "Also write an SVG log-log plot of both controllers (like Fig. 7)");
}

int BodeCommand::run() const {
  if (!(ke_ > 0.0) || !std::isfinite(ke_)) throw UsageError("--ke must be a positive stiffness, got " + fmt(ke_));
  if (!(servo_T_ >= 0.0) || !std::isfinite(servo_T_))
    throw UsageError("--servo-time-constant must be >= 0, got " + fmt(servo_T_));
  TorqueLoopGains g;
  g.P = control::TransferFunction::servo(servo_T_);
  g.C = parseTf(c_, "--C");
  g.CA = parseTf(ca_, "--CA");
  g.CB = parseTf(cb_, "--CB");
  const std::vector<double> f = freqs_.empty() ? control::logSpace(0.1, 100.0, 61) : parseFreqs(freqs_);
  const TorqueController kind = controller_ == "1dof" ? TorqueController::OneDof : TorqueController::TwoDof;
  const std::string csv = control::bodeCsv(kind, g, ke_, f);
  if (output_.empty()) {
    std::cout << csv;
    std::cout.flush();
    if (!std::cout) throw InputError("standard output: write failed");
  } else {
    writeAtomically(output_, csv);
  }
  if (!plot_.empty()) writeAtomically(plot_, svgPlot(g, ke_));
  return kExitOk;
}

}  // namespace fulcrum::cli
