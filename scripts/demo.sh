#!/usr/bin/env bash
# Set-up, build and run the main demo: the paper's kick (Fig. 15) on the
# project's 26-DOF humanoid — standing on the right leg, the left leg swings
# while the right ankle balances — with its figures, summary and 3D replay page.
set -euo pipefail
FULCRUM_SETUP=demo
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
OUT="$FULCRUM_ROOT/out/humanoid_kick"
"$BUILD_DIR/apps/fulcrum" run "$FULCRUM_ROOT/scenarios/humanoid_kick.yaml" --out "$OUT" --figures --view
echo
echo "summary:  $OUT/summary.json"
echo "figures:  $OUT/sticks.png, torque.png, zmp.png, com.png, foot_angle.png"
echo "replay:   $OUT/view.html (open it in a browser: one file, no server; docs/viewer.md)"
echo "signals:  $OUT/signals.csv    log: $OUT/run.flog (replay: $BUILD_DIR/apps/fulcrum replay $OUT/run.flog)"
