#include "fulcrum/control/transfer_function.h"

#include <cctype>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "fulcrum/engine/numbers.h"

namespace fulcrum::control {

namespace {

void trim(Poly& p) {
  while (p.size() > 1 && p.back() == 0.0) p.pop_back();
}

int degree(const Poly& p) {
  for (int k = static_cast<int>(p.size()) - 1; k >= 0; --k)
    if (p[k] != 0.0) return k;
  return -1;
}

Poly polyPow(const Poly& p, int n) {
  Poly r{1.0};
  for (int k = 0; k < n; ++k) r = polyMul(r, p);
  return r;
}

}  // namespace

std::vector<double> parseNumberList(const std::string& s, const std::string& what) {
  std::vector<double> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    // Leading blanks are allowed ("1, 2"), as std::stod allowed them; the number itself is read
    // locale-independently (fulcrum::parseNumber).
    const std::size_t start = item.find_first_not_of(" \t\n\r\f\v");
    double x = 0.0;
    const NumberStatus st = start == std::string::npos ? NumberStatus::NotANumber : parseNumber(std::string_view(item).substr(start), x);
    if (st == NumberStatus::NotANumber && (start == std::string::npos || !std::isdigit(static_cast<unsigned char>(item[start]))))
      throw std::invalid_argument(what + ": '" + item + "' is not a number");
    if (st != NumberStatus::Ok || !std::isfinite(x)) throw std::invalid_argument(what + ": '" + item + "' is not a finite number");
    out.push_back(x);
  }
  if (out.empty()) throw std::invalid_argument(what + ": no coefficients");
  return out;
}

Poly polyMul(const Poly& a, const Poly& b) {
  Poly r(a.size() + b.size() - 1, 0.0);
  for (size_t i = 0; i < a.size(); ++i)
    for (size_t j = 0; j < b.size(); ++j) r[i + j] += a[i] * b[j];
  return r;
}

Poly polyAdd(const Poly& a, const Poly& b) {
  Poly r(std::max(a.size(), b.size()), 0.0);
  for (size_t i = 0; i < a.size(); ++i) r[i] += a[i];
  for (size_t i = 0; i < b.size(); ++i) r[i] += b[i];
  return r;
}

Complex polyEval(const Poly& p, Complex s) {
  Complex r = 0.0;
  for (size_t k = p.size(); k-- > 0;) r = r * s + p[k];
  return r;
}

TransferFunction::TransferFunction(Poly num, Poly den) : num_(std::move(num)), den_(std::move(den)) {
  if (num_.empty()) num_ = {0.0};
  for (double c : num_)
    if (!std::isfinite(c)) throw std::invalid_argument("transfer function: numerator coefficient is not finite");
  for (double c : den_)
    if (!std::isfinite(c)) throw std::invalid_argument("transfer function: denominator coefficient is not finite");
  if (degree(den_) < 0) throw std::invalid_argument("transfer function: denominator is zero");
  trim(num_);
  trim(den_);
}

Complex TransferFunction::atFrequency(double hz) const { return (*this)(Complex(0.0, 2.0 * M_PI * hz)); }

TransferFunction TransferFunction::operator*(const TransferFunction& o) const {
  return TransferFunction(polyMul(num_, o.num_), polyMul(den_, o.den_));
}

TransferFunction TransferFunction::operator+(const TransferFunction& o) const {
  return TransferFunction(polyAdd(polyMul(num_, o.den_), polyMul(o.num_, den_)), polyMul(den_, o.den_));
}

TransferFunction TransferFunction::operator*(double k) const {
  Poly n = num_;
  for (double& c : n) c *= k;
  return TransferFunction(n, den_);
}

bool TransferFunction::isProper() const { return degree(num_) <= degree(den_); }

std::string TransferFunction::str() const {
  auto poly = [](const Poly& p) {
    std::ostringstream s;
    s.precision(6);
    bool first = true;
    for (size_t k = p.size(); k-- > 0;) {
      if (p[k] == 0.0) continue;
      if (!first) s << (p[k] < 0 ? " - " : " + ");
      else if (p[k] < 0) s << "-";
      const double a = std::abs(p[k]);
      if (k == 0 || a != 1.0) s << a;
      if (k >= 1) s << (k == 0 || a != 1.0 ? " " : "") << "s";
      if (k >= 2) s << "^" << k;
      first = false;
    }
    if (first) s << "0";
    return s.str();
  };
  return "(" + poly(num_) + ") / (" + poly(den_) + ")";
}

TransferFunction parseTransferFunction(const std::string& text) {
  if (text.rfind("pi:", 0) == 0) {
    const auto v = parseNumberList(text.substr(3), "pi");
    if (v.size() != 2) throw std::invalid_argument("pi: expected 'pi:kp,ki'");
    return TransferFunction::pi(v[0], v[1]);
  }
  if (text.rfind("num:", 0) == 0) {
    const size_t sep = text.find(";den:");
    if (sep == std::string::npos) throw std::invalid_argument("'" + text + "': expected 'num:c0,c1,...;den:d0,d1,...'");
    return TransferFunction(parseNumberList(text.substr(4, sep - 4), "num"), parseNumberList(text.substr(sep + 5), "den"));
  }
  const auto v = parseNumberList(text, "gain");
  if (v.size() != 1) throw std::invalid_argument("'" + text + "': expected a number, 'pi:kp,ki' or 'num:...;den:...'");
  return TransferFunction::constant(v[0]);
}

DiscreteSystem::DiscreteSystem(const TransferFunction& tf, double h) {
  if (!(h > 0.0) || !std::isfinite(h)) throw std::invalid_argument("discretisation: sample time must be positive");
  if (!tf.isProper()) throw std::invalid_argument("discretisation: " + tf.str() + " is not proper");
  const int n = std::max(degree(tf.den()), 0);
  const double c = 2.0 / h;
  const Poly zm{-1.0, 1.0}, zp{1.0, 1.0};
  auto map = [&](const Poly& p) {
    Poly r{0.0};
    for (int k = 0; k < static_cast<int>(p.size()); ++k) {
      if (p[k] == 0.0) continue;
      Poly term = polyMul(polyPow(zm, k), polyPow(zp, n - k));
      for (double& x : term) x *= p[k] * std::pow(c, k);
      r = polyAdd(r, term);
    }
    r.resize(n + 1, 0.0);
    // Coefficient of z^(n-j) becomes the coefficient of z^-j.
    Poly out(n + 1);
    for (int j = 0; j <= n; ++j) out[j] = r[n - j];
    return out;
  };
  b_ = map(tf.num());
  a_ = map(tf.den());
  const double a0 = a_[0];
  if (a0 == 0.0) throw std::invalid_argument("discretisation: " + tf.str() + " has a pole at s = 2/h");
  for (double& x : b_) x /= a0;
  for (double& x : a_) x /= a0;
  state_.assign(n, 0.0);
}

double DiscreteSystem::step(double u, double lo, double hi) {
  const double y = b_[0] * u + (state_.empty() ? 0.0 : state_[0]);
  const double yc = y > hi ? hi : (y < lo ? lo : y);
  const size_t n = state_.size();
  for (size_t i = 0; i < n; ++i) {
    const double next = i + 1 < n ? state_[i + 1] : 0.0;
    state_[i] = b_[i + 1] * u - a_[i + 1] * yc + next;
  }
  return yc;
}

void DiscreteSystem::setState(const std::vector<double>& s) {
  if (s.size() != state_.size()) throw std::invalid_argument("discrete system: state size mismatch");
  state_ = s;
}

}  // namespace fulcrum::control
