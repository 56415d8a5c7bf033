#!/usr/bin/env bash
# Registered by tests/CMakeLists.txt as viewer.cli / viewer.browser when node
# was not found at configure time: skipped (exit 77) with the reason, and a
# failure under CI=true.
echo "$1: node was not found when configuring (scripts/setup.sh installs nodejs; then reconfigure)"
if [ "${CI:-}" = true ]; then
  echo "$1: CI=true: a missing node is a failure, not a skip"
  exit 1
fi
exit 77
