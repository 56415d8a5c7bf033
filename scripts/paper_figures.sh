#!/usr/bin/env bash
# Runs the paper's scenarios (scenarios/*.yaml) with the built `fulcrum`, draws
# their figures (scripts/plot_run.py, matplotlib) and copies them and the
# metrics table into docs/ (docs/figures/, docs/paper-metrics.md), which
# docs/paper-reproduction.md shows. Run scripts/demo.sh or scripts/test.sh first
# to build the tool. Outputs of the runs stay in out/paper/<scenario>/, with
# each run's 3D replay page out/paper/<scenario>/view.html (fulcrum run --view,
# docs/viewer.md; 2-4 MB each, not committed).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
FULCRUM="${FULCRUM_BUILD_DIR:-$ROOT/build}/apps/fulcrum"
OUT="$ROOT/out/paper"
FIGS="$ROOT/docs/figures"
mkdir -p "$OUT" "$FIGS"
SCENARIOS=(
  pendulum_moving_floor_1dof pendulum_moving_floor_2dof
  pendulum_free_fall_1dof pendulum_free_fall_2dof
  humanoid_sit_pick_stand humanoid_kick
  humanoid_push_one_leg humanoid_tilting_floor
)
for s in "${SCENARIOS[@]}"; do
  echo "fulcrum run scenarios/$s.yaml"
  "$FULCRUM" run "$ROOT/scenarios/$s.yaml" --out "$OUT/$s" --quiet --figures --view
  case "$s" in
    pendulum_*) keep=(sticks torque foot_angle zmp) ;;
    *) keep=(sticks torque zmp com) ;;
  esac
  for f in "${keep[@]}"; do cp "$OUT/$s/$f.png" "$FIGS/${s}_$f.png"; done
done
python3 "$ROOT/scripts/paper_table.py" "$OUT" "${SCENARIOS[@]}" > "$ROOT/docs/paper-metrics.md"
echo "wrote docs/figures/*.png and docs/paper-metrics.md; replay pages: out/paper/*/view.html"
