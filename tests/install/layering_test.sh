#!/usr/bin/env bash
# The libraries depend only downward (docs/embedding.md, "Libraries"):
#   engine <- sim <- io;  engine <- robots;  engine <- control;  all <- scenario <- c;  scenario <- view
# Checked twice: the #include lines of each library's public headers and
# sources, and the DT_NEEDED entries of the built shared libraries.
#   layering_test.sh SOURCE_DIR LIB_DIR
set -euo pipefail
SRC="$1"; LIBS="$2"
status=0
fail() { echo "layering: FAIL: $*" >&2; status=1; }

# name:folder:allowed include prefixes (besides <...> system headers and own)
check_includes() {
  local name="$1" dir="$2"; shift 2
  local allowed="fulcrum/$name/|fulcrum/version.h"
  for a in "$@"; do allowed="$allowed|$a"; done
  while IFS= read -r line; do
    file="${line%%:*}"; inc="$(echo "$line" | sed -E 's/.*#include "([^"]+)".*/\1/')"
    case "$file" in */src/*) [[ "$inc" != */* ]] && continue;; esac  # a private header beside the source
    [[ "$inc" =~ ^($allowed) ]] || fail "$file includes \"$inc\" ($name may use only: $allowed)"
  done < <(grep -rH '#include "' "$SRC/$dir/include" "$SRC/$dir/src" 2>/dev/null || true)
  local third
  third="$(grep -rlE '#include <(nlohmann|yaml-cpp|urdf)' "$SRC/$dir/include" 2>/dev/null || true)"
  [ -z "$third" ] || fail "$name public headers include third-party types: $third"
}
check_includes engine engine
check_includes sim engine/sim "fulcrum/engine/"
check_includes io engine/io "fulcrum/engine/" "fulcrum/sim/"
check_includes robots robots "fulcrum/engine/"
check_includes control control "fulcrum/engine/"
check_includes view viewer/page "fulcrum/engine/" "fulcrum/sim/" "fulcrum/io/" "fulcrum/robots/" "fulcrum/scenario/"
# Eigen is the engine's only third-party dependency.
others="$(grep -rhoE '#include <[a-z_]+[/.][^>]*>' "$SRC/engine/include" "$SRC/engine/src" | grep -vE '<Eigen/' || true)"
[ -z "$others" ] || fail "fulcrum::engine includes a non-Eigen library header: $others"

# DT_NEEDED of the built libraries: fulcrum libraries allowed per library; the
# C/C++ runtime always; third-party ones listed.
runtime='^lib(stdc\+\+|m|gcc_s|c|pthread)\.so'
check_needed() {
  local name="$1"; shift
  local so
  so="$(ls "$LIBS"/libfulcrum_$name.so 2>/dev/null || true)"
  if [ -z "$so" ]; then echo "layering: libfulcrum_$name.so not built (static build?): skipped"; return; fi
  for n in $(readelf -d "$so" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p'); do
    [[ "$n" =~ $runtime ]] && continue
    ok=0
    for a in "$@"; do [[ "$n" =~ ^$a ]] && ok=1; done
    [ $ok = 1 ] || fail "libfulcrum_$name.so needs $n (allowed: $*)"
  done
}
check_needed engine
check_needed sim libfulcrum_engine
check_needed io libfulcrum_sim libfulcrum_engine
check_needed robots libfulcrum_engine liburdfdom libconsole_bridge libtinyxml
check_needed control libfulcrum_engine
check_needed view libfulcrum_
[ $status = 0 ] && echo "layering: OK"
exit $status
