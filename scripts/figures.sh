#!/usr/bin/env bash
# Regenerates the figures in docs/ with the built `fulcrum` tool (run scripts/demo.sh or
# scripts/test.sh first to build it). k_e = 200 N m/rad as in docs/control.md.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
FULCRUM="${FULCRUM_BUILD_DIR:-$ROOT/build}/apps/fulcrum"
# Analytic curves with the responses measured in simulation as markers (--measure).
"$FULCRUM" bode --controller 1dof --ke 200 --measure --output "$ROOT/docs/fig5_1dof_ke200.csv" --plot "$ROOT/docs/fig5_bode_ke200.svg"
"$FULCRUM" bode --controller 2dof --ke 200 --measure --output "$ROOT/docs/fig7_2dof_ke200.csv" --plot "$ROOT/docs/fig7_bode_ke200.svg"
echo "wrote docs/fig5_1dof_ke200.csv docs/fig5_bode_ke200.svg docs/fig7_2dof_ke200.csv docs/fig7_bode_ke200.svg"
