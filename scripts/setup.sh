#!/usr/bin/env bash
# Installs the Debian packages Fulcrum needs (only the missing ones), then
# configures and builds a release build in ./build. Sourced by demo.sh/test.sh.
set -euo pipefail

FULCRUM_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${FULCRUM_BUILD_DIR:-$FULCRUM_ROOT/build}"

PACKAGES=(
  build-essential cmake pkg-config
  libeigen3-dev liburdfdom-dev liburdfdom-tools
  libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev nlohmann-json3-dev libyaml-cpp-dev python3-matplotlib
  # GNU time: the peak-memory test of the streamed outputs (bench/memory_bound.sh).
  time
  # The Python module (bindings/python) and its tests.
  python3-dev pybind11-dev python3-numpy python3-pytest
  # Sweeps on a Dask cluster (fulcrum.sweep(client=...), docs/sweeps.md) and their tests.
  python3-distributed python3-dask
  # The fuzz targets (libFuzzer) and sanitizer builds (scripts/fuzz.sh, sanitize.sh).
  clang libclang-rt-14-dev llvm
  libmujoco-dev libqhull-dev
  # Peer engines for bench/peers (docs/peers.md); each is optional at configure time.
  libdart-dev libdart-utils-urdf-dev libbullet-dev libbullet-extras-dev
  libsimbody-dev liborocos-kdl-dev libkdl-parser-dev libode-dev
  # fulcrum view (docs/viewer.md): its browser tests drive Debian's chromium.
  # Node 20 and npm are used when present; else Debian's nodejs and npm.
  chromium
)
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
cmake -S "$FULCRUM_ROOT" -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release ${FULCRUM_CMAKE_ARGS:-}
cmake --build "$BUILD_DIR" -j "$JOBS"
