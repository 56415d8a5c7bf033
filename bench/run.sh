#!/usr/bin/env bash
# Builds the benchmarks (release, the project's flags) and runs them, writing
# Google Benchmark JSON and the markdown tables into OUT_DIR.
#
#   bench/run.sh [OUT_DIR] [extra Google Benchmark flags...]
#
# OUT_DIR defaults to build-bench/results/<UTC date-time>. It receives
#   algorithms.json  per-robot benchmarks (fulcrum_bench_algorithms)
#   scaling.json     chains / binary trees of 8..1024 bodies (fulcrum_bench_scaling)
#   machine.txt      CPU, compiler, flags, git revision, date
#   tables.md        bench/table.py applied to the two JSON files (CPU time per call)
#   tables_real_time.md  the same with wall-clock time
#
# Environment:
#   FULCRUM_BENCH_BUILD_DIR  build directory       (default: <repo>/build-bench)
#   REPS                     repetitions per bench (default: 10; the tables report medians)
#   MIN_TIME                 seconds per repetition (default: 0.2)
#   FILTER                   --benchmark_filter regex (default: all)
#   ONLY                     "algorithms" or "scaling" to run one binary (default: both)
#   FULCRUM_ROBOTS_DIR       robots folder (default: <repo>/../shared/robots)
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${FULCRUM_BENCH_BUILD_DIR:-$ROOT/build-bench}"
OUT_DIR="${1:-$BUILD_DIR/results/$(date -u +%Y%m%dT%H%M%SZ)}"
shift || true
REPS="${REPS:-10}"
MIN_TIME="${MIN_TIME:-0.2}"
FILTER="${FILTER:-.}"
ONLY="${ONLY:-}"
JOBS="$(nproc 2>/dev/null || echo 2)"

cmake -S "$ROOT" -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release -DFULCRUM_BUILD_TESTS=OFF >/dev/null
cmake --build "$BUILD_DIR" -j "$JOBS" --target fulcrum_bench_algorithms fulcrum_bench_scaling

mkdir -p "$OUT_DIR"
OUT_DIR="$(cd "$OUT_DIR" && pwd)"

{
  echo "date: $(date -u +%Y-%m-%dT%H:%M:%SZ)"
  echo "git: $(git -C "$ROOT" rev-parse --short HEAD 2>/dev/null || echo unknown)$(git -C "$ROOT" diff --quiet -- engine 2>/dev/null || echo ' (engine/ modified)')"
  echo "cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//')"
  echo "mhz: $(grep -m1 'cpu MHz' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//')"
  echo "cores: $(nproc)"
  echo "compiler: $(c++ --version | head -n1)"
  # The flags actually used for the engine (from the compilation database).
  echo "flags: $(python3 -c 'import json,sys,shlex
cmds=[c for c in json.load(open(sys.argv[1])) if c["file"].endswith("engine/algorithms/aba.cpp")]
args=shlex.split(cmds[0]["command"]) if cmds else []
print(" ".join(a for a in args[1:] if a.startswith(("-O","-f","-m","-D","-g","-std"))))' "$BUILD_DIR/compile_commands.json" 2>/dev/null || echo unknown)"
  echo "kernel: $(uname -sr)"
  echo "load average at start: $(cut -d' ' -f1-3 /proc/loadavg)"
  echo "reps: $REPS  min_time: ${MIN_TIME}s  interleaved repetitions"
} > "$OUT_DIR/machine.txt"
cat "$OUT_DIR/machine.txt"

COMMON=(
  "--benchmark_repetitions=$REPS"
  "--benchmark_min_time=$MIN_TIME"
  "--benchmark_enable_random_interleaving=true"
  "--benchmark_display_aggregates_only=true"
  "--benchmark_filter=$FILTER"
  "--benchmark_out_format=json"
)

jsons=()
if [ -z "$ONLY" ] || [ "$ONLY" = algorithms ]; then
  "$BUILD_DIR/bench/fulcrum_bench_algorithms" "${COMMON[@]}" \
    "--benchmark_out=$OUT_DIR/algorithms.json" "$@"
  # No file when nothing ran (robots folder absent or the filter matched nothing).
  if [ -s "$OUT_DIR/algorithms.json" ]; then jsons+=("$OUT_DIR/algorithms.json"); fi
fi
if [ -z "$ONLY" ] || [ "$ONLY" = scaling ]; then
  "$BUILD_DIR/bench/fulcrum_bench_scaling" "${COMMON[@]}" \
    "--benchmark_out=$OUT_DIR/scaling.json" "$@"
  if [ -s "$OUT_DIR/scaling.json" ]; then jsons+=("$OUT_DIR/scaling.json"); fi
fi

echo "load average at end: $(cut -d' ' -f1-3 /proc/loadavg)" >> "$OUT_DIR/machine.txt"
if [ "${#jsons[@]}" -eq 0 ]; then echo "no benchmark results"; exit 0; fi
python3 "$ROOT/bench/table.py" "${jsons[@]}" > "$OUT_DIR/tables.md"
python3 "$ROOT/bench/table.py" --time real "${jsons[@]}" > "$OUT_DIR/tables_real_time.md"
echo
echo "results in $OUT_DIR"
cat "$OUT_DIR/tables.md"
