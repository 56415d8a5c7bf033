// The checks of a caller's arrays before an algorithm reads them, shared by
// every binding (the C API, the Python module) so that the same input is
// accepted or refused with the same message everywhere.
#pragma once

#include <string>

#include "fulcrum/engine/model.h"

namespace fulcrum {

// Every entry of x[0, n) finite. Returns "" when good (no allocation), else one
// line naming the entry: "v[3] is not finite (nan)"; with row >= 0 the entry is
// named as a matrix entry "V[row, 3]".
std::string checkFinite(const char* name, const double* x, long n, long row = -1);

// A configuration q (nq entries) of m: finite and, for a floating base, a base
// quaternion q[3:7] that can be normalised (squared norm above 1e-20). Returns
// "" when good, else "q[3:7]: the base quaternion is zero" or the entry that is
// not finite (row as in checkFinite).
std::string checkConfiguration(const Model& m, const char* name, const double* q, long row = -1);

}  // namespace fulcrum

namespace fulcrum {

// The most threads one call may start (Python's aba_batch(threads=), the
// sweeps' jobs): far above any core count the engine is run on, and far below
// the point where the system refuses new threads. 0 means "all cores".
inline constexpr long kMaxThreads = 256;

// "" when 0 <= n <= kMaxThreads, else one line naming `name` and the range.
std::string checkThreadCount(const char* name, long n);

}  // namespace fulcrum
