// Rational transfer functions in s, evaluated at s = j w, and their Tustin
// discretisation for controllers running at a fixed rate.
#pragma once

#include <algorithm>
#include <complex>
#include <string>
#include <vector>

namespace fulcrum::control {

using Complex = std::complex<double>;

// A polynomial in s with coefficients in ascending powers: c[0] + c[1] s + ...
using Poly = std::vector<double>;

Poly polyMul(const Poly& a, const Poly& b);
Poly polyAdd(const Poly& a, const Poly& b);
Complex polyEval(const Poly& p, Complex s);

class TransferFunction {
 public:
  TransferFunction() : num_{0.0}, den_{1.0} {}
  TransferFunction(Poly num, Poly den);  // throws std::invalid_argument on a zero denominator
  static TransferFunction constant(double k) { return TransferFunction({k}, {1.0}); }
  static TransferFunction s() { return TransferFunction({0.0, 1.0}, {1.0}); }
  // The paper's servo: P = 1 / (s (T s + 1)).
  static TransferFunction servo(double T) { return TransferFunction({1.0}, {0.0, 1.0, T}); }
  // Proportional-integral: kp + ki / s = (kp s + ki) / s.
  static TransferFunction pi(double kp, double ki) { return TransferFunction({ki, kp}, {0.0, 1.0}); }

  Complex operator()(Complex s) const { return polyEval(num_, s) / polyEval(den_, s); }
  Complex atFrequency(double hz) const;  // value at s = j 2 pi f

  TransferFunction operator*(const TransferFunction& o) const;
  TransferFunction operator+(const TransferFunction& o) const;
  TransferFunction operator*(double k) const;

  const Poly& num() const { return num_; }
  const Poly& den() const { return den_; }
  bool isProper() const;     // deg num <= deg den
  std::string str() const;   // e.g. "(0.25 s + 8.33) / (s)"

 private:
  Poly num_, den_;
};

// Parses "1,2.5,3" into finite numbers; throws std::invalid_argument naming `what`
// and the bad item.
std::vector<double> parseNumberList(const std::string& text, const std::string& what);

// Parses "0.3", "pi:kp,ki", or "num:c0,c1,...;den:d0,d1,..." (ascending powers).
TransferFunction parseTransferFunction(const std::string& text);

// A discrete-time system from the Tustin (bilinear) map s = (2/h)(z-1)/(z+1),
// in transposed direct form II. Proper transfer functions only.
class DiscreteSystem {
 public:
  DiscreteSystem() = default;
  DiscreteSystem(const TransferFunction& tf, double h);
  // One sample: returns y[k] for input u[k]. If the output is clamped to
  // [lo, hi], the state is updated with the clamped output (anti-windup by
  // back-calculation of the state), so an integrator does not wind up.
  double step(double u, double lo = -1e300, double hi = 1e300);
  void reset() { std::fill(state_.begin(), state_.end(), 0.0); }
  const std::vector<double>& state() const { return state_; }
  void setState(const std::vector<double>& s);
  // Reads state().size() doubles from s (no allocation); returns the end.
  const double* setState(const double* s) {
    std::copy(s, s + state_.size(), state_.begin());
    return s + state_.size();
  }

 private:
  std::vector<double> b_, a_;      // normalised: a_[0] = 1 (descending powers of z^-1)
  std::vector<double> state_;
};

}  // namespace fulcrum::control
