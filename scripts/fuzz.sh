#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, -DFULCRUM_FUZZ=ON, in build-fuzz/) and
# runs one of them, or all, on its committed corpus (docs/fuzzing.md):
#
#   scripts/fuzz.sh TARGET SECONDS [--merge]   TARGET: urdf scenario dynamics log checkpoint all
#   scripts/fuzz.sh --seeds                    rewrite the seed corpora from the repository's files
#
# New inputs go to a scratch folder; --merge folds the ones that add coverage
# into tests/fuzz/corpus/<target>/ (libFuzzer -merge=1) for a longer local
# campaign (only the seeds are committed). A crash, a leak, a
# sanitizer report or a broken invariant stops the run with status 1 and
# leaves the input in build-fuzz/findings/<target>/. The last line per target
# is a summary: seconds, executions, coverage, features, corpus size.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${FULCRUM_FUZZ_BUILD_DIR:-$ROOT/build-fuzz}"
CORPUS="$ROOT/tests/fuzz/corpus"
DICT="$ROOT/tests/fuzz/dict"
TARGETS=(urdf scenario dynamics log checkpoint)

build() {
  if [ ! -f "$BUILD/CMakeCache.txt" ]; then
    # -O1 -gline-tables-only, as OSS-Fuzz builds: quick to build, symbolised reports.
    cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang \
      -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" \
      -DFULCRUM_FUZZ=ON -DFULCRUM_BUILD_TESTS=OFF -DFULCRUM_BUILD_BENCH=OFF -DFULCRUM_PEERS=OFF -DFULCRUM_INSTALL=OFF \
      ${FULCRUM_CMAKE_ARGS:-} > "$BUILD.configure.log" 2>&1 || { cat "$BUILD.configure.log"; exit 1; }
  fi
  cmake --build "$BUILD" -j "$(nproc 2>/dev/null || echo 2)" --target "$@" > "$BUILD.build.log" 2>&1 ||
    { tail -n 50 "$BUILD.build.log"; exit 1; }
}

dict_of() {
  case "$1" in
    urdf) echo "$DICT/urdf.dict" ;;
    scenario) echo "$DICT/yaml.dict" ;;
    dynamics) echo "$DICT/json.dict" ;;
    log) echo "$DICT/log.dict" ;;
    checkpoint) echo "$DICT/checkpoint.dict" ;;
  esac
}

# One seed: a prefix byte (the target's option byte, "" for none) and a file.
seed() {  # seed TARGET PREFIX_OCTAL FILE NAME
  local out="$CORPUS/$1/$4"
  if [ -n "$2" ]; then printf "\\$2" > "$out"; else : > "$out"; fi
  cat "$3" >> "$out"
}

seeds() {
  build fuzz_make_seeds
  rm -rf "${CORPUS:?}"/{urdf,scenario,dynamics,log,checkpoint}
  mkdir -p "$CORPUS"/{urdf,scenario,dynamics,log,checkpoint}
  local f b
  # URDF: the bundled models (fixed and floating) and every test model, good and bad.
  for f in "$ROOT"/robots/models/*.urdf; do
    b="$(basename "$f" .urdf)"
    seed urdf 000 "$f" "$b.fixed"; seed urdf 001 "$f" "$b.floating"
  done
  for f in "$ROOT"/tests/data/*.urdf "$ROOT"/tests/data/*/*.urdf; do
    b="$(basename "$(dirname "$f")")_$(basename "$f" .urdf)"
    seed urdf 000 "$f" "$b"
  done
  # Scenarios: the bundled ones, the test fixtures, the fuzz assets.
  for f in "$ROOT"/scenarios/*.yaml "$ROOT"/tests/data/*/*.yaml "$ROOT"/tests/fuzz/assets/*.yaml; do
    seed scenario "" "$f" "$(basename "$(dirname "$f")")_$(basename "$f")"
  done
  # Dynamics inputs: the pendulum's (option byte 0) and the humanoid's (1).
  seed dynamics 000 "$ROOT/tests/data/cli/good_states.json" pendulum_good.json
  seed dynamics 001 "$ROOT/tests/fuzz/assets/humanoid_states.json" humanoid_states.json
  for f in "$ROOT"/tests/data/bad/*.json; do
    seed dynamics 000 "$f" "pendulum_$(basename "$f")"; seed dynamics 001 "$f" "humanoid_$(basename "$f")"
  done
  # Logs and checkpoints: recorded from the fuzz assets.
  "$BUILD/tests/fuzz/fuzz_make_seeds" "$CORPUS"
}

run() {  # run TARGET SECONDS MERGE
  local t="$1" secs="$2" merge="$3"
  local scratch findings log
  scratch="$(mktemp -d)"
  findings="$BUILD/findings/$t"
  log="$BUILD/fuzz_$t.log"
  mkdir -p "$findings"
  local status=0
  # -close_fd_mask=1: replay's and log-csv's stdout is not the fuzzer's output.
  "$BUILD/tests/fuzz/fuzz_$t" "$scratch" "$CORPUS/$t" -dict="$(dict_of "$t")" -max_total_time="$secs" \
    -timeout=20 -rss_limit_mb=4096 -max_len=262144 -print_final_stats=1 -close_fd_mask=1 \
    -artifact_prefix="$findings/" > "$log" 2>&1 || status=$?
  if [ "$merge" = 1 ] && [ "$status" = 0 ]; then
    "$BUILD/tests/fuzz/fuzz_$t" -merge=1 "$CORPUS/$t" "$scratch" -close_fd_mask=1 >> "$log" 2>&1 || status=$?
  fi
  local execs ft cov corp
  execs="$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -n 1)"
  cov="$(grep -o 'cov: [0-9]*' "$log" | tail -n 1 | grep -o '[0-9]*')"
  ft="$(grep -o 'ft: [0-9]*' "$log" | tail -n 1 | grep -o '[0-9]*')"
  corp="$(grep -o 'corp: [0-9]*' "$log" | tail -n 1 | grep -o '[0-9]*')"
  rm -rf "$scratch"
  if [ "$status" != 0 ]; then
    grep -E 'FUZZ FINDING|ERROR: |SUMMARY: |Test unit written|runtime error' "$log" | head -n 20 >&2 || true
    echo "fuzz_$t: FINDING after ${secs} s at most (log: $log, input in $findings/)" >&2
    return 1
  fi
  echo "fuzz_$t: ${secs} s, ${execs:-?} executions, cov ${cov:-?}, ft ${ft:-?}, corpus ${corp:-?} (log: $log)"
}

if [ "${1:-}" = "--seeds" ]; then
  seeds
  exit 0
fi
if [ $# -lt 2 ]; then
  echo "usage: scripts/fuzz.sh TARGET SECONDS [--merge] (TARGET: ${TARGETS[*]} all) | scripts/fuzz.sh --seeds" >&2
  exit 2
fi
target="$1"; secs="$2"; merge=0
[ "${3:-}" = "--merge" ] && merge=1
if [ "$target" = all ]; then list=("${TARGETS[@]}"); else list=("$target"); fi
for t in "${list[@]}"; do
  case " ${TARGETS[*]} " in *" $t "*) ;; *) echo "unknown fuzz target '$t' (${TARGETS[*]} all)" >&2; exit 2 ;; esac
done
build $(printf 'fuzz_%s ' "${list[@]}")
failed=0
for t in "${list[@]}"; do run "$t" "$secs" "$merge" || failed=1; done
exit "$failed"
