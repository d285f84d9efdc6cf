#!/usr/bin/env bash
# The main job of the quick start: set up what it needs (tools/setup.sh main: no test, training,
# Slurm or browser packages), build the `vgrasp` command line alone, then run a small clearing
# experiment in simulation — steps background, one camera, the paper's method (vcloud) against the
# reference (gpd), 2 rounds of 5 trials each on evaluation seeds 1000.. — and print its Table 2.
# About 7 minutes on a fresh 2-core machine, most of it installing and building. Extra arguments
# go to `vgrasp experiment` (e.g. --rounds 10 --trials 10, or --full for the paper's 12 stages;
# see tools/table2.sh). Both detectors run with step IV's clearance tests (--clearance), the
# candidates the shipped classifier was trained on, and vcloud's palm key point passes where a
# camera saw past it (--palm-sight), as in tools/table2.sh. Every detection that gave no success gets a
# 3D page (--html failed): $out/index.html links them.
set -euo pipefail
cd "$(dirname "$0")/.."
t0=$SECONDS
# Progress: one line per package set up, then ninja's [n/N] (one updating line on a terminal).
echo "run.sh: setting up and building the command line (about 6 minutes on a fresh 2-core machine)"
./tools/build.sh --main
t1=$SECONDS
out=out/quickstart
rm -rf "$out"  # a fresh run each time (an experiment resumes from its folder otherwise)
./build/release/tools/vgrasp experiment --backgrounds steps --cameras 1 --detectors vcloud,gpd \
  --rounds 2 --trials 5 --clearance --palm-sight --jobs 2 --html failed --out "$out" "$@"
/usr/bin/python3 tools/plot_results.py "$out" >/dev/null && echo "figures: $out/fig15_success.png, fig16_time.png, fig17_removed.png"
# The index again, now with the figures: open it in a browser (a 3D page per failed detection).
./build/release/tools/vgrasp table2 --out "$out" --html | tail -1
echo "run.sh: set-up and build $((t1 - t0)) s, experiment and figures $((SECONDS - t1)) s"
