#!/usr/bin/env bash
# Installs what is missing (tools/setup.sh), configures and builds a CMake preset (default release).
set -euo pipefail
cd "$(dirname "$0")/.."
preset=${1:-release}
./tools/setup.sh
if [ ! -f "build/$preset/build.ninja" ]; then
  cmake --preset "$preset" >/dev/null
fi
cmake --build --preset "$preset"
