#!/usr/bin/env bash
# Does a -march=native build (FULCRUM_NATIVE=ON) simulate bit for bit like the
# portable one? Builds the CLI `fulcrum` twice (portable in build-portable,
# native in build-native; only that target), runs every scenario in
# scenarios/*.yaml with both and compares, per scenario, the final state hash
# and the whole-run hash of summary.json (the FNV-1a of every step's state
# hash) and the bytes of the two logs (run.flog). Where they differ, the native
# binary replays the portable log (`fulcrum replay`), which names the first
# step and field that differ. Prints a table; exit 0 when every scenario is
# identical, 1 otherwise (2 on a build or run failure).
#
# Environment:
#   FULCRUM_PORTABLE_BUILD_DIR  portable build folder (default build-portable;
#                               configured with FULCRUM_NATIVE=OFF, so an existing
#                               release build can be reused)
#   FULCRUM_NATIVE_BUILD_DIR    native build folder (default build-native)
#   FULCRUM_NATIVE_CXX_FLAGS    extra flags for the native build only (passed as
#                               CMAKE_CXX_FLAGS / CMAKE_C_FLAGS; FULCRUM_NATIVE itself
#                               adds -march=native and, on x86, -mno-fma)
#   FULCRUM_HASH_OUT            where the runs go (default out/native_hashes)
#   JOBS                        build jobs (default 2)
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
PORTABLE="${FULCRUM_PORTABLE_BUILD_DIR:-$ROOT/build-portable}"
NATIVE="${FULCRUM_NATIVE_BUILD_DIR:-$ROOT/build-native}"
NATIVE_FLAGS="${FULCRUM_NATIVE_CXX_FLAGS:-}"
OUT="${FULCRUM_HASH_OUT:-$ROOT/out/native_hashes}"
JOBS="${JOBS:-2}"

build() {  # dir ON|OFF extra-flags
  local dir="$1" native="$2" flags="$3"
  echo "native_hashes: building fulcrum in $dir (FULCRUM_NATIVE=$native${flags:+, flags $flags})" >&2
  cmake -S "$ROOT" -B "$dir" -DCMAKE_BUILD_TYPE=Release -DFULCRUM_NATIVE="$native" \
    -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_C_FLAGS="$flags" > "$dir.configure.log" 2>&1 ||
    { cat "$dir.configure.log" >&2; exit 2; }
  cmake --build "$dir" --target fulcrum -j "$JOBS" > "$dir.build.log" 2>&1 ||
    { tail -n 40 "$dir.build.log" >&2; exit 2; }
}
build "$PORTABLE" OFF ""
build "$NATIVE" ON "$NATIVE_FLAGS"

json() {  # file key -> the string value of a top-level key of summary.json
  sed -n "s/^  \"$2\": \"\\([^\"]*\\)\".*/\\1/p" "$1"
}

rm -rf "$OUT"
mkdir -p "$OUT/portable" "$OUT/native"
all_same=1
rows=()
t_start=$(date +%s)
for yaml in "$ROOT"/scenarios/*.yaml; do
  name="$(basename "$yaml" .yaml)"
  declare -A sh rh secs
  for variant in portable native; do
    if [ "$variant" = portable ]; then bin="$PORTABLE/apps/fulcrum"; else bin="$NATIVE/apps/fulcrum"; fi
    dir="$OUT/$variant/$name"
    t0=$(date +%s.%N)
    if ! "$bin" run -q -o "$dir" "$yaml" > "$dir.out" 2>&1; then
      # A diverged run still writes its summary; anything else is a failure.
      [ -f "$dir/summary.json" ] || { echo "native_hashes: $variant run of $name failed:" >&2; cat "$dir.out" >&2; exit 2; }
    fi
    secs[$variant]=$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }')
    sh[$variant]="$(json "$dir/summary.json" state_hash)"
    rh[$variant]="$(json "$dir/summary.json" run_hash)"
  done
  log_same=no
  cmp -s "$OUT/portable/$name/run.flog" "$OUT/native/$name/run.flog" && log_same=yes
  same=yes
  if [ "${sh[portable]}" != "${sh[native]}" ] || [ "${rh[portable]}" != "${rh[native]}" ] || [ "$log_same" != yes ]; then
    same=no
    all_same=0
    # The first difference: the native binary replays the portable log.
    "$NATIVE/apps/fulcrum" replay "$OUT/portable/$name/run.flog" > "$OUT/$name.replay.txt" 2>&1 || true
  fi
  rows+=("$name|${sh[portable]}|${sh[native]}|${rh[portable]}|${rh[native]}|$log_same|$same|${secs[portable]}|${secs[native]}")
  unset sh rh secs
done

printf '\n%-28s | %-18s | %-18s | %-4s | %-4s | %-4s | %s\n' scenario "portable state" "native state" "run" "log" "same" "wall s (p/n)"
printf '%s\n' "-----------------------------+--------------------+--------------------+------+------+------+-------------"
for r in "${rows[@]}"; do
  IFS='|' read -r n sp sn rp rn lg sm tp tn <<< "$r"
  run_same=no
  [ "$rp" = "$rn" ] && run_same=yes
  printf '%-28s | %-18s | %-18s | %-4s | %-4s | %-4s | %s / %s\n' "$n" "$sp" "$sn" "$run_same" "$lg" "$sm" "$tp" "$tn"
done
echo
echo "state = summary.json state_hash (final state); run = summary.json run_hash (every step's state hash);"
echo "log = run.flog byte for byte; runs in $OUT ($(( $(date +%s) - t_start )) s)"
for yaml in "$ROOT"/scenarios/*.yaml; do
  name="$(basename "$yaml" .yaml)"
  if [ -f "$OUT/$name.replay.txt" ]; then echo "$name: native replay of the portable log: $(head -n 1 "$OUT/$name.replay.txt")"; fi
done
if [ "$all_same" = 1 ]; then
  echo "native_hashes: all ${#rows[@]} scenarios identical"
  exit 0
fi
echo "native_hashes: the native build differs from the portable one"
exit 1
