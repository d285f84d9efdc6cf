#!/usr/bin/env bash
# The whole test suite: set up, build (release preset, or the one named), run ctest on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
preset=${1:-release}
./tools/build.sh "$preset"
ctest --preset "$preset" -j2
