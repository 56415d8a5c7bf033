#!/usr/bin/env bash
# The test suite under AddressSanitizer + UndefinedBehaviorSanitizer (every
# report fatal: -fno-sanitize-recover=all) and LeakSanitizer, in build-asan/
# (docs/fuzzing.md, "Sanitizers"). Everything is instrumented: the libraries,
# the CLI, the C API and every test binary. Left out: the Python module (it
# would need libasan preloaded into python3), the benchmarks and the peer
# engines, and the install tests (they configure and build their own
# consumers), and the paper reproductions (below). Assumes scripts/setup.sh ran (the packages are there).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${FULCRUM_ASAN_BUILD_DIR:-$ROOT/build-asan}"
JOBS="$(nproc 2>/dev/null || echo 2)"
# -O1 -g1 (as sanitizer builds usually are: quick to build, symbolised
# reports) and no NDEBUG: assertions, Eigen's index checks included, are on.
cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
  -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1" -DFULCRUM_SANITIZE=ON \
  -DFULCRUM_BUILD_BENCH=OFF -DFULCRUM_PEERS=OFF -DFULCRUM_PYTHON=OFF ${FULCRUM_CMAKE_ARGS:-} > "$BUILD.configure.log" 2>&1 ||
  { cat "$BUILD.configure.log"; exit 1; }
cmake --build "$BUILD" -j "$JOBS"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
export LSAN_OPTIONS="report_objects=1"
export FULCRUM_TEST_TIME_SCALE=5  # the CLI tests' subprocess timeouts (tests/cli_run.h)
# Also left out: the paper reproductions (scenario.paper.*: full-length runs of
# the paper's experiments, 4-6 min each under the sanitizers; the same code runs
# in the shorter scenario, balance and log tests), and the viewer's browser test
# (the page's JavaScript does not change with the sanitizers; fulcrum view's C++
# runs under them in viewer.cli), and the peak-memory comparison (memory.*:
# ASan's shadow memory is not the program's; the streaming code runs under the
# sanitizers in the scenario and log tests).
ctest --test-dir "$BUILD" --output-on-failure -j "$JOBS" --timeout 1800 -E '^install\.|^scenario\.paper\.|^viewer\.browser|^memory\.'
