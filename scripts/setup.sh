#!/usr/bin/env bash
# Installs the Debian packages Fulcrum needs (only the missing ones), then
# configures and builds a release build in ./build. Sourced by demo.sh/test.sh.
#
# FULCRUM_SETUP=demo (set by demo.sh): only what the demo needs, the CLI and
# its libraries, matplotlib for the figures and the viewer's JavaScript; no
# tests, benchmarks, peer engines, Python module, sanitizer or fuzz toolchain.
# Anything else (test.sh): everything, and every target built.
set -euo pipefail

FULCRUM_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${FULCRUM_BUILD_DIR:-$FULCRUM_ROOT/build}"
SETUP_MODE="${FULCRUM_SETUP:-all}"

# What the CLI, its libraries and `fulcrum run --figures --view` need.
DEMO_PACKAGES=(
  build-essential cmake pkg-config
  libeigen3-dev liburdfdom-dev libcli11-dev nlohmann-json3-dev libyaml-cpp-dev
  python3-matplotlib
  # URDF meshes (STL, OBJ, COLLADA): libfulcrum_robots reads them with assimp
  # (fulcrum view's page, the collision hulls).
  libassimp-dev
  # The collision meshes' convex hulls (libfulcrum_scenario, collisions.h).
  libqhull-dev
)
PACKAGES=(
  "${DEMO_PACKAGES[@]}"
  liburdfdom-tools
  libgtest-dev libgmock-dev libbenchmark-dev
  # GNU time: the peak-memory test of the streamed outputs (bench/memory_bound.sh).
  time
  # The Python module (bindings/python) and its tests.
  python3-dev pybind11-dev python3-numpy python3-pytest
  # Sweeps on a Dask cluster (fulcrum.sweep(client=...), docs/sweeps.md) and their tests.
  python3-distributed python3-dask
  # The fuzz targets (libFuzzer) and sanitizer builds (scripts/fuzz.sh, sanitize.sh).
  clang libclang-rt-14-dev llvm
  libmujoco-dev
  # Peer engines for bench/peers (docs/peers.md); each is optional at configure time.
  libdart-dev libdart-utils-urdf-dev libbullet-dev libbullet-extras-dev
  libsimbody-dev liborocos-kdl-dev libkdl-parser-dev libode-dev
  # The locale tests (tests/locale_test.cpp, c_api.locale, python.locale) need
  # a comma-decimal locale; `locales` has the sources localedef compiles below.
  locales
  # fulcrum view (docs/viewer.md): its browser tests drive Debian's chromium.
  # Node 20 and npm are used when present; else Debian's nodejs and npm.
  chromium
)
if [ "$SETUP_MODE" = demo ]; then
  PACKAGES=("${DEMO_PACKAGES[@]}")
fi
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
  PACKAGES+=(nodejs npm)
fi

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ "${#missing[@]}" -gt 0 ]; then
  echo "fulcrum: installing ${missing[*]}"
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -y -q
  $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

# de_DE.UTF-8 for the locale tests (numbers must not depend on the process
# locale). Generated once; under CI=true the tests fail if it is missing.
if ! locale -a 2>/dev/null | grep -qix 'de_DE\.utf-\?8'; then
  echo "fulcrum: generating the de_DE.UTF-8 locale for the locale tests (localedef)"
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  $SUDO localedef -i de_DE -f UTF-8 de_DE.UTF-8 ||
    echo "fulcrum: warning: could not generate de_DE.UTF-8: the locale tests skip (fail under CI=true)" >&2
fi

# The viewer's JavaScript libraries (three.js, uPlot; puppeteer-core for the
# browser tests), pinned by viewer/package-lock.json. `npm ci` only when
# node_modules is missing or older than the lock file.
VIEWER_DIR="$FULCRUM_ROOT/viewer"
if [ ! -f "$VIEWER_DIR/node_modules/.package-lock.json" ] ||
   [ "$VIEWER_DIR/package-lock.json" -nt "$VIEWER_DIR/node_modules/.package-lock.json" ]; then
  echo "fulcrum: installing the viewer's npm packages (npm ci in viewer/)"
  (cd "$VIEWER_DIR" && npm ci --no-audit --no-fund)
fi

JOBS="$(nproc 2>/dev/null || echo 2)"
if [ "$SETUP_MODE" = demo ]; then
  # The same build folder as the tests: the options are set both ways, so a
  # later test.sh turns the rest on and builds only what is missing.
  PARTS=OFF
  TARGETS=(--target fulcrum)
else
  PARTS=ON
  TARGETS=()
fi
cmake -S "$FULCRUM_ROOT" -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release \
  -DFULCRUM_BUILD_TESTS=$PARTS -DFULCRUM_BUILD_BENCH=$PARTS -DFULCRUM_PEERS=$PARTS \
  -DFULCRUM_PYTHON=$PARTS -DFULCRUM_ORACLE_MUJOCO=$PARTS ${FULCRUM_CMAKE_ARGS:-}
cmake --build "$BUILD_DIR" -j "$JOBS" "${TARGETS[@]}"
