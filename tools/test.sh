#!/usr/bin/env bash
# The whole test suite: set up, build (release preset, or the one named), run ctest on 2 cores
# with a ROS master for the hardware backend's end-to-end tests (started here if none runs).
set -euo pipefail
cd "$(dirname "$0")/.."
preset=${1:-release}
./tools/build.sh "$preset"
./tools/with_rosmaster.sh ctest --preset "$preset" -j2
