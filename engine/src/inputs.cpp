#include "fulcrum/engine/inputs.h"

#include <cmath>

namespace fulcrum {

namespace {

std::string entryName(const char* name, long row, const std::string& index) {
  return std::string(name) + "[" + (row >= 0 ? std::to_string(row) + ", " : std::string()) + index + "]";
}

std::string numberText(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  return formatNumber(x);
}

}  // namespace

std::string checkFinite(const char* name, const double* x, long n, long row) {
  for (long k = 0; k < n; ++k)
    if (!std::isfinite(x[k])) return entryName(name, row, std::to_string(k)) + " is not finite (" + numberText(x[k]) + ")";
  return {};
}

std::string checkConfiguration(const Model& m, const char* name, const double* q, long row) {
  std::string e = checkFinite(name, q, m.nq, row);
  if (!e.empty() || !m.floating) return e;
  const double n2 = q[3] * q[3] + q[4] * q[4] + q[5] * q[5] + q[6] * q[6];
  if (!(n2 > 1e-20)) return entryName(name, row, "3:7") + ": the base quaternion is zero";
  return {};
}

}  // namespace fulcrum

namespace fulcrum {

std::string checkThreadCount(const char* name, long n) {
  if (n >= 0 && n <= kMaxThreads) return {};
  return std::string(name) + " = " + std::to_string(n) + " is out of range [0, " + std::to_string(kMaxThreads) +
         "] (0: all cores)";
}

}  // namespace fulcrum
