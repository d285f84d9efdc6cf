#!/usr/bin/env bash
# The main job of the quick start: set up, build, then render a steps scene from both cameras and
# print a one-screen summary. Extra arguments go to `vgrasp render` (e.g. --scene pillars --seed 7).
set -euo pipefail
cd "$(dirname "$0")/.."
./tools/build.sh release >/dev/null
exec ./build/release/tools/vgrasp render --scene steps --seed 1 --out out/quickstart "$@"
