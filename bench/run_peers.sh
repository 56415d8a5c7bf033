#!/usr/bin/env bash
# Builds and runs fulcrum_bench_peers (Fulcrum and every peer engine found, on
# the same robots and states) and writes the side-by-side tables.
#
#   bench/run_peers.sh [OUT_DIR] [extra Google Benchmark flags...]
#
# OUT_DIR (default build-peers/results/<UTC date-time>) receives peers.json,
# machine.txt and tables.md (bench/peers_table.py: medians over the
# repetitions, ratio peer / Fulcrum). Environment: FULCRUM_PEERS_BUILD_DIR
# (default <repo>/build-peers), REPS (default 5), MIN_TIME (default 0.1 s),
# FILTER (--benchmark_filter regex, default all).
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${FULCRUM_PEERS_BUILD_DIR:-$ROOT/build-peers}"
OUT_DIR="${1:-$BUILD_DIR/results/$(date -u +%Y%m%dT%H%M%SZ)}"
shift || true
REPS="${REPS:-5}"
MIN_TIME="${MIN_TIME:-0.1}"
FILTER="${FILTER:-.}"

cmake -S "$ROOT" -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release -DFULCRUM_PEERS=ON >/dev/null
cmake --build "$BUILD_DIR" -j 2 --target fulcrum_bench_peers

mkdir -p "$OUT_DIR"
OUT_DIR="$(cd "$OUT_DIR" && pwd)"
{
  echo "date: $(date -u +%Y-%m-%dT%H:%M:%SZ)"
  echo "git: $(git -C "$ROOT" rev-parse --short HEAD 2>/dev/null || echo unknown)"
  echo "cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//'), $(nproc) cores"
  echo "compiler: $(c++ --version | head -n1)"
  echo "flags: $(grep -m1 CMAKE_CXX_FLAGS_RELEASE "$BUILD_DIR/CMakeCache.txt" | cut -d= -f2-) -ffp-contract=off -fno-fast-math -std=c++20"
  for p in libmujoco-dev libdart-dev libbullet-dev libsimbody-dev liborocos-kdl-dev libode-dev; do
    echo "$p: $(dpkg-query -W -f='${Version}' "$p" 2>/dev/null || echo absent)"
  done
  echo "load average at start: $(cut -d' ' -f1-3 /proc/loadavg)"
  echo "reps: $REPS  min_time: ${MIN_TIME}s  interleaved repetitions"
} > "$OUT_DIR/machine.txt"
cat "$OUT_DIR/machine.txt"

"$BUILD_DIR/bench/peers/fulcrum_bench_peers" \
  "--benchmark_repetitions=$REPS" "--benchmark_min_time=$MIN_TIME" \
  "--benchmark_enable_random_interleaving=true" "--benchmark_display_aggregates_only=true" \
  "--benchmark_filter=$FILTER" "--benchmark_out_format=json" "--benchmark_out=$OUT_DIR/peers.json" "$@" \
  2> >(grep -v -E 'Warning|Inertia|BodyNode' >&2)
echo "load average at end: $(cut -d' ' -f1-3 /proc/loadavg)" >> "$OUT_DIR/machine.txt"
python3 "$ROOT/bench/peers_table.py" "$OUT_DIR/peers.json" > "$OUT_DIR/tables.md"
echo "results in $OUT_DIR"
cat "$OUT_DIR/tables.md"
