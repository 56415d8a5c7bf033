#!/usr/bin/env bash
# Peak resident memory of `fulcrum run humanoid_kick` (signals.csv, sticks.csv,
# run.flog, summary.json) and of `fulcrum replay` and `fulcrum log-csv` on its
# log, for a short and a long run: the outputs are streamed, so the long
# run's peaks must not exceed the short run's by more than MARGIN_KB.
#   bench/memory_bound.sh FULCRUM SHORT_S LONG_S [MARGIN_KB]
# ctest runs it as memory.bounded_outputs (5 s vs 30 s) and, with
# -DFULCRUM_LONG_TESTS=ON, as memory.bounded_outputs_long (60 s vs 600 s,
# label "long"; docs/scenarios.md has the numbers and times).
set -euo pipefail
FULCRUM="$1"; SHORT="$2"; LONG="$3"; MARGIN_KB="${4:-4096}"
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT

peak() {  # peak LABEL COMMAND...: prints the maximum resident set size in kB
  local label="$1"; shift
  local t0 t1
  t0=$(date +%s%N)
  /usr/bin/time -v -o "$WORK/time.txt" "$@" > /dev/null
  t1=$(date +%s%N)
  local kb
  kb=$(sed -n 's/^[[:space:]]*Maximum resident set size (kbytes): //p' "$WORK/time.txt")
  printf '%-28s peak %7d kB  wall %5d ms\n' "$label" "$kb" $(((t1 - t0) / 1000000)) >&2
  echo "$kb"
}

fail=0
declare -A P
for d in "$SHORT" "$LONG"; do
  out="$WORK/kick_$d"
  P[run_$d]=$(peak "run --duration $d" "$FULCRUM" run "$ROOT/scenarios/humanoid_kick.yaml" --duration "$d" --out "$out" --quiet)
  P[csv_$d]=$(peak "log-csv ($d s)" "$FULCRUM" log-csv "$out/run.flog" --output "$out/log.csv")
  P[replay_$d]=$(peak "replay ($d s)" "$FULCRUM" replay "$out/run.flog")
  rows=$(($(wc -l < "$out/signals.csv") - 1))
  echo "  $d s: signals.csv $rows rows, run.flog $(stat -c %s "$out/run.flog") bytes" >&2
  rm -f "$out/run.flog" "$out/log.csv"
done
for what in run csv replay; do
  s=${P[${what}_$SHORT]}; l=${P[${what}_$LONG]}
  if [ "$l" -gt $((s + MARGIN_KB)) ]; then
    echo "FAIL: $what: ${l} kB at $LONG s > ${s} kB at $SHORT s + ${MARGIN_KB} kB" >&2
    fail=1
  else
    echo "ok: $what: ${l} kB at $LONG s <= ${s} kB at $SHORT s + ${MARGIN_KB} kB" >&2
  fi
done
exit $fail
