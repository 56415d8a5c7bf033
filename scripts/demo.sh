#!/usr/bin/env bash
# Set-up, build and run the main demo: info and dynamics of the bundled robot.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
"$BUILD_DIR/apps/fulcrum" demo
