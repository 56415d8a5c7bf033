#include "bode_command.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "fulcrum/control/torque_analysis.h"
#include "fulcrum/scenario/torque_rig.h"
#include "common.h"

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

void writeAtomically(const std::string& path, const std::string& text) { writeOutputFile(path, text); }

struct MeasuredCurves {
  std::vector<control::MeasuredTorqueResponse> one, two;  // empty: not measured
};

// Log-log plot of |G1| and |G2/k_e| for both controllers (2DOF solid, 1DOF dashed),
// with the measured points as markers (2DOF circles, 1DOF squares) when given.
// With kind == OneDof only the 1DOF curves are drawn (like Fig. 5).
std::string svgPlot(const TorqueLoopGains& g, double ke, const MeasuredCurves& meas, TorqueController kind) {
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
  for (Curve c : curves) {
    if (kind == TorqueController::OneDof) {
      if (c.kind != TorqueController::OneDof) continue;
      c.dash = "";  // alone: solid
    }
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
    const auto& pts = c.kind == TorqueController::TwoDof ? meas.two : meas.one;
    for (const auto& m : pts) {
      const double v = c.g2 ? std::abs(m.g2) / ke : std::abs(m.g1);
      if (c.kind == TorqueController::TwoDof)
        s << "<circle cx=\"" << X(m.hz) << "\" cy=\"" << Y(v) << "\" r=\"4\" fill=\"none\" stroke=\"" << c.color
          << "\" stroke-width=\"1.5\"/>\n";
      else
        s << "<rect x=\"" << X(m.hz) - 3.5 << "\" y=\"" << Y(v) - 3.5 << "\" width=\"7\" height=\"7\" fill=\"none\" stroke=\""
          << c.color << "\" stroke-width=\"1.5\"/>\n";
    }
  }
  if (!meas.one.empty() || !meas.two.empty())
    s << "<text x=\"" << x0 + 10 << "\" y=\"" << y0 + 20 + 18 * row + 4 << "\">markers: measured in simulation ("
      << (kind == TorqueController::OneDof ? "[]" : "2DOF o, 1DOF []") << ")</text>\n";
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
  cmd_->add_option("--plot", plot_,
                   "Also write an SVG log-log plot: 2dof overlays both controllers (like Fig. 7), 1dof shows it alone "
                   "(like Fig. 5)");
  cmd_->add_flag("--measure", measure_,
                 "Also measure the responses in simulation (servo + compliant sole, 1 kHz controller) and append "
                 "measured_* columns; the plot gets the measured points");
  cmd_->add_option("--armature", armature_, "--measure: the servo's reflected rotor inertia [kg m^2] (default 1)");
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
  std::string csv = control::bodeCsv(kind, g, ke_, f);
  MeasuredCurves meas;
  control::TorqueRigSpec rig;
  rig.ke = ke_;
  rig.time_constant = servo_T_;
  rig.armature = armature_;
  if (measure_) {
    if (!(servo_T_ > 0.0)) throw UsageError("--measure needs a positive --servo-time-constant");
    if (!(armature_ >= 0.0) || !std::isfinite(armature_)) throw UsageError("--armature must be >= 0, got " + fmt(armature_));
    const double fmax = 0.25 / (rig.dt * rig.control_every);
    for (double x : f)
      if (x > fmax) throw UsageError("--measure: " + fmt(x) + " Hz is above a quarter of the 1 kHz controller rate");
    // The analytic columns stay first; the measured ones are appended.
    std::istringstream in(csv);
    std::string line, out;
    std::getline(in, line);
    out = line + ",measured_g1_mag,measured_g1_phase_deg,measured_g2_over_ke_mag,measured_g2_phase_deg\n";
    for (double x : f) {
      std::getline(in, line);
      control::MeasuredTorqueResponse m;
      try {
        m = control::measureTorqueResponse(kind, g, rig, x);
      } catch (const std::exception& e) {
        throw InputError(std::string("--measure at ") + fmt(x) + " Hz: " + e.what());
      }
      out += line;
      for (double v : {std::abs(m.g1), std::arg(m.g1) * 180.0 / M_PI, std::abs(m.g2) / ke_, std::arg(m.g2) * 180.0 / M_PI})
        out += "," + formatGeneral(v, 17);
      out += "\n";
    }
    csv = out;
  }
  if (output_.empty()) {
    std::cout << csv;
    std::cout.flush();
    if (!std::cout) throw InputError("standard output: write failed");
  } else {
    writeAtomically(output_, csv);
  }
  if (!plot_.empty()) {
    if (measure_) {
      for (double x : control::logSpace(0.1, 100.0, 10)) {
        meas.one.push_back(control::measureTorqueResponse(TorqueController::OneDof, g, rig, x));
        if (kind == TorqueController::TwoDof)
          meas.two.push_back(control::measureTorqueResponse(TorqueController::TwoDof, g, rig, x));
      }
    }
    writeAtomically(plot_, svgPlot(g, ke_, meas, kind));
  }
  return kExitOk;
}

}  // namespace fulcrum::cli
