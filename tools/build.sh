#!/usr/bin/env bash
# Installs what is missing (tools/setup.sh), configures and builds a CMake preset.
#   tools/build.sh [PRESET]   everything of the preset (default release), after `setup.sh all`
#   tools/build.sh --main     only the `vgrasp` command line of the release preset, after
#                             `setup.sh main` (the quick start's main job)
# The build is configured again whenever setup.sh installed something, so that a build first
# configured by the main job (no GoogleTest, no ROS1) gains the suites and the hardware backend.
set -euo pipefail
cd "$(dirname "$0")/.."
profile=all
targets=()
if [ "${1:-}" = "--main" ]; then
  profile=main
  targets=(--target vgrasp)
  shift
fi
preset=${1:-release}
setup_log=$(mktemp)
trap 'rm -f "$setup_log"' EXIT
./tools/setup.sh "$profile" | tee "$setup_log"
if [ ! -f "build/$preset/build.ninja" ] || grep -q '^setup.sh: installed' "$setup_log"; then
  cmake --preset "$preset" >/dev/null
fi
cmake --build --preset "$preset" "${targets[@]}"
