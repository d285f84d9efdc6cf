#!/usr/bin/env bash
# The paper's full Table 2 in simulation: 3 backgrounds x 1, 2 cameras x vcloud, gpd, 10 rounds of
# 10 trials each (paper §4.2), evaluation seeds 1000..1009, two worker processes. Resumes when run
# again after an interruption (results/table2/rounds keeps the finished rounds). Writes
# results/table2/{trials.jsonl, timings.jsonl, table2.md, table2.csv, failures.md, fig15-17}.
# Both detectors run with step IV's clearance tests (--clearance, core/hand_clearance.h), the
# candidates the shipped classifier was trained on (models/classifier/README.md), and step V's
# palm key point passes where a camera saw past it (--palm-sight, core/visibility_filter.h; only
# the vcloud detector applies step V). Both are extensions, recorded in results/table2/manifest.json.
set -euo pipefail
cd "$(dirname "$0")/.."
./tools/build.sh release
out=${OUT:-results/table2}
start=$(date +%s)
./build/release/tools/vgrasp experiment --full --clearance --palm-sight --jobs 2 --out "$out" "$@"
/usr/bin/python3 tools/plot_results.py "$out"
wall=$(( $(date +%s) - start ))
/usr/bin/python3 tools/time_split.py "$out" "$wall" 2
echo "wall time: $wall s"
