#!/usr/bin/env bash
# Set-up, build and run the whole test suite: the release build's tests, then
# the same suite under ASan + UBSan + LSan (scripts/sanitize.sh), then every
# fuzz target for 30 s on its committed corpus (scripts/fuzz.sh). docs/fuzzing.md.
# FULCRUM_TEST_QUICK=1 runs the release build's tests only (a development loop).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
stage() { echo "fulcrum: test stage '$1' took $(( $(date +%s) - $2 )) s"; }
t0=$(date +%s)
ctest --test-dir "$BUILD_DIR" --output-on-failure -j "$JOBS" --timeout 1200
stage release "$t0"
if [ "${FULCRUM_TEST_QUICK:-0}" = 1 ]; then exit 0; fi
t0=$(date +%s)
bash "$FULCRUM_ROOT/scripts/sanitize.sh"
stage sanitizers "$t0"
t0=$(date +%s)
bash "$FULCRUM_ROOT/scripts/fuzz.sh" all "${FULCRUM_FUZZ_SECONDS:-30}"
stage fuzz "$t0"
