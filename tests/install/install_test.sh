#!/usr/bin/env bash
# Install -> move -> consume (docs/embedding.md). Run by ctest as install.*:
#   install_test.sh BUILD_DIR SOURCE_DIR WORK_DIR PYTHON
# 1. cmake --install BUILD --prefix WORK/p1, then moves WORK/p1 to WORK/moved;
# 2. no installed file names the build or the source tree (text or binary),
#    every RUNPATH is relative ($ORIGIN), no installed header includes
#    nlohmann, yaml-cpp or urdfdom;
# 3. the moved CLI runs (--version, demo, an installed scenario) without
#    LD_LIBRARY_PATH;
# 4. an out-of-tree C++ consumer (find_package(fulcrum 0.2 REQUIRED)), a C
#    consumer (pkg-config fulcrum) and the Python module work from the moved
#    prefix.
set -euo pipefail
BUILD="$(cd "$1" && pwd)"; SRC="$(cd "$2" && pwd)"; WORK="$3"; PY="$4"
rm -rf "$WORK"; mkdir -p "$WORK"; WORK="$(cd "$WORK" && pwd)"
fail() { echo "install_test: FAIL: $*" >&2; exit 1; }
unset LD_LIBRARY_PATH FULCRUM_DATA_DIR

cmake --install "$BUILD" --prefix "$WORK/p1" >"$WORK/install.log"
mv "$WORK/p1" "$WORK/moved"
P="$WORK/moved"
LIBDIR="$(cd "$P" && ls -d lib* | head -1)"
echo "installed $(find "$P" -type f | wc -l) files; libdir $LIBDIR"

# 2. Relocatable: no build- or source-tree path anywhere.
for path in "$BUILD" "$SRC"; do
  hits="$(grep -rlF -- "$path" "$P" || true)"
  [ -z "$hits" ] || fail "installed files name $path: $hits"
done
for f in $(find "$P" -type f \( -name '*.so*' -o -perm -u+x \)); do
  if file "$f" | grep -q ELF; then
    rp="$(readelf -d "$f" | sed -n 's/.*(RUNPATH).*\[\(.*\)\]/\1/p; s/.*(RPATH).*\[\(.*\)\]/\1/p')"
    for entry in ${rp//:/ }; do
      case "$entry" in \$ORIGIN*) ;; *) fail "$f has a non-relative RUNPATH entry '$entry'";; esac
    done
  fi
done
bad_headers="$(grep -rlE '#include <(nlohmann|yaml-cpp|urdf_|urdf_model|urdf_parser)' "$P/include" || true)"
[ -z "$bad_headers" ] || fail "installed headers expose third-party types: $bad_headers"
for need in include/fulcrum/fulcrum.hpp include/fulcrum/fulcrum.h include/fulcrum/version.h \
            "$LIBDIR/cmake/fulcrum/fulcrumConfig.cmake" "$LIBDIR/cmake/fulcrum/fulcrumConfigVersion.cmake" \
            "$LIBDIR/pkgconfig/fulcrum.pc" share/fulcrum/scenarios/pendulum_moving_floor_2dof.yaml \
            share/fulcrum/robots/models/humanoid26.urdf share/fulcrum/scripts/plot_run.py bin/fulcrum; do
  [ -e "$P/$need" ] || fail "missing $need"
done
for lib in engine sim io robots control scenario view c; do
  ls "$P/$LIBDIR"/libfulcrum_$lib.so.0.2* >/dev/null 2>&1 || fail "missing libfulcrum_$lib.so with SOVERSION 0.2"
done
[ -z "$(find "$P/include" -path '*/src/*' -o -name 'pass.h' -o -name 'json_describe.h')" ] || fail "internal headers installed"

# 3. The moved CLI.
"$P/bin/fulcrum" --version | grep -qx "0.2.0" || fail "fulcrum --version is not 0.2.0: $("$P/bin/fulcrum" --version)"
"$P/bin/fulcrum" demo >"$WORK/demo.txt" || fail "fulcrum demo failed from the moved prefix"
(cd "$WORK" && "$P/bin/fulcrum" run "$P/share/fulcrum/scenarios/pendulum_moving_floor_2dof.yaml" --duration 0.1 \
   --out "$WORK/run" --quiet) || fail "installed scenario did not run from the moved prefix"
grep -q '"state_hash"' "$WORK/run/summary.json" || fail "no state_hash in summary.json"
# The replay page, from the installed viewer files (cmake --install copies them
# from viewer/node_modules, or fails naming the missing file): always checked.
for f in src/index.html src/viewer.js node_modules/three/build/three.core.js node_modules/three/build/three.module.js \
         node_modules/three/examples/jsm/controls/OrbitControls.js node_modules/uplot/dist/uPlot.esm.js \
         node_modules/uplot/dist/uPlot.min.css node_modules/three/LICENSE node_modules/uplot/LICENSE; do
  [ -f "$P/share/fulcrum/viewer/$f" ] || fail "the installed viewer lacks share/fulcrum/viewer/$f (fulcrum view would fail)"
done
"$P/bin/fulcrum" view "$WORK/run" --quiet || fail "fulcrum view failed from the moved prefix"
grep -q 'id="fulcrum-data"' "$WORK/run/view.html" || fail "no data in the page fulcrum view wrote from the moved prefix"
grep -q 'data-module="three/core"' "$WORK/run/view.html" || fail "the page fulcrum view wrote from the moved prefix has no three.js"
# The Python module's fulcrum.view finds the same installed files (below, 4c).

# 4a. C++ consumer with find_package.
cmake -S "$SRC/tests/install/consumer_cpp" -B "$WORK/consumer_cpp" -DCMAKE_PREFIX_PATH="$P" \
  -DEMBED_SOURCE="$SRC/docs/examples/embed.cpp" -DCMAKE_BUILD_TYPE=Release >"$WORK/consumer_cpp.log" \
  || { cat "$WORK/consumer_cpp.log"; fail "consumer configure"; }
cmake --build "$WORK/consumer_cpp" >>"$WORK/consumer_cpp.log" 2>&1 || { cat "$WORK/consumer_cpp.log"; fail "consumer build"; }
"$WORK/consumer_cpp/embed" "$P/share/fulcrum/robots/models/humanoid26.urdf" \
  "$P/share/fulcrum/scenarios/pendulum_free_fall_2dof.yaml" | tee "$WORK/embed_cpp.txt"
grep -q "state_hash 0x" "$WORK/embed_cpp.txt" || fail "C++ consumer printed no state hash"

# 4b. C consumer with pkg-config.
export PKG_CONFIG_PATH="$P/$LIBDIR/pkgconfig"
[ "$(pkg-config --modversion fulcrum)" = "0.2.0" ] || fail "pkg-config version"
cc -std=c99 -Wall -Wextra -pedantic -o "$WORK/embed_c" "$SRC/docs/examples/embed.c" $(pkg-config --cflags --libs fulcrum) \
  -Wl,-rpath,"$(pkg-config --variable=libdir fulcrum)" || fail "C consumer build"
"$WORK/embed_c" "$P/share/fulcrum/robots/models/humanoid26.urdf" \
  "$P/share/fulcrum/scenarios/pendulum_free_fall_2dof.yaml" | tee "$WORK/embed_c.txt"
grep -q "0x[0-9a-f]\{16\}" "$WORK/embed_c.txt" || fail "C consumer printed no state hash"

# 4c. Python from the moved prefix.
PYDIR="$P/$LIBDIR/python3/dist-packages"
if [ -d "$PYDIR/fulcrum" ]; then
  PYTHONPATH="$PYDIR" "$PY" -c "
import fulcrum, numpy as np
assert fulcrum.__version__ == '0.2.0', fulcrum.__version__
m = fulcrum.load_urdf('$P/share/fulcrum/robots/models/humanoid26.urdf', floating=True)
d = fulcrum.Data(m)
q = np.zeros(m.nq); q[3] = 1.0; q[2] = 1.0
a = fulcrum.aba(m, d, q, np.zeros(m.nv), np.zeros(m.nv))
# Free fall at rest: the base falls at g, the joints do not move.
assert np.allclose(a[3:6], [0.0, 0.0, -9.81], rtol=0, atol=1e-9), a[:6]
assert np.abs(a[:3]).max() < 1e-9 and np.abs(a[6:]).max() < 1e-9, a
page = fulcrum.view('$WORK/run', '$WORK/run/view_py.html')
assert open(page, encoding='utf-8').read().count('data-module=') == 7, page
print('python', fulcrum.__file__, m.nv)
" || fail "Python module from the moved prefix"
else
  fail "no Python module installed in $PYDIR"
fi
echo "install_test: OK"
