#!/usr/bin/env bash
# The main job of the quick start: set up, build, then run a small clearing experiment in
# simulation — steps background, one camera, the paper's method (vcloud) against the reference
# (gpd), 2 rounds of 5 trials each on evaluation seeds 1000.. — and print its Table 2. A few
# minutes on 2 cores. Extra arguments go to `vgrasp experiment` (e.g. --rounds 10 --trials 10, or
# --full for the paper's 12 stages; see tools/table2.sh). Both detectors run with step IV's
# clearance tests (--clearance), the candidates the shipped classifier was trained on. Every
# detection that gave no success gets a 3D page (--html failed): $out/index.html links them.
set -euo pipefail
cd "$(dirname "$0")/.."
# The build shows its progress (one updating line on a terminal; ninja's lines in a log).
echo "run.sh: setting up and building (a first build takes ~4 minutes on 2 cores)"
./tools/build.sh release
out=out/quickstart
rm -rf "$out"  # a fresh run each time (an experiment resumes from its folder otherwise)
./build/release/tools/vgrasp experiment --backgrounds steps --cameras 1 --detectors vcloud,gpd \
  --rounds 2 --trials 5 --clearance --jobs 2 --html failed --out "$out" "$@"
/usr/bin/python3 tools/plot_results.py "$out" >/dev/null && echo "figures: $out/fig15_success.png, fig16_time.png, fig17_removed.png"
# The index again, now with the figures: open it in a browser (a 3D page per failed detection).
./build/release/tools/vgrasp table2 --out "$out" --html | tail -1
