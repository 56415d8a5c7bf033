// Shared by the libFuzzer targets (docs/fuzzing.md). An invariant that does
// not hold is a finding: the target prints why and aborts, so libFuzzer saves
// the input as a crash.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>

#include "fulcrum/engine/spatial.h"

namespace fulcrum::fuzz {

[[noreturn]] inline void finding(const std::string& why) {
  std::fprintf(stderr, "FUZZ FINDING: %s\n", why.c_str());
  std::abort();
}

inline bool allFinite(const VecX& x) { return x.allFinite(); }

// An error message must be one line that says something.
inline void checkMessage(const char* where, const std::string& what) {
  if (what.empty()) finding(std::string(where) + ": empty error message");
  if (what.find('\n') != std::string::npos && what.find('\n') + 1 != what.size())
    finding(std::string(where) + ": error message of several lines: " + what);
}

// The folder of the fuzz assets (models and scenarios the seeds refer to by
// relative path): $FULCRUM_FUZZ_ASSETS, else the source tree's.
inline std::string assetsDir() {
  const char* env = std::getenv("FULCRUM_FUZZ_ASSETS");
  return env && *env ? std::string(env) : std::string(FULCRUM_FUZZ_ASSETS_DIR);
}

}  // namespace fulcrum::fuzz
