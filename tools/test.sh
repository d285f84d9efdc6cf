#!/usr/bin/env bash
# The whole test suite: set up (every package, tools/setup.sh all), build (release preset, or the
# one named), run ctest on 2 cores with a ROS master for the hardware backend's end-to-end tests
# (started here if none runs). Prints each phase's wall time at the end; with VGRASP_PHASE_LOG=FILE
# it also appends them there (.ci/run's summary).
set -euo pipefail
cd "$(dirname "$0")/.."
preset=${1:-release}
t0=$SECONDS
./tools/build.sh "$preset"
t1=$SECONDS
./tools/with_rosmaster.sh ctest --preset "$preset" -j2
t2=$SECONDS
summary="test.sh $preset: set-up and build $((t1 - t0)) s, tests $((t2 - t1)) s"
echo "$summary"
[ -z "${VGRASP_PHASE_LOG:-}" ] || echo "$summary" >>"$VGRASP_PHASE_LOG"
