#!/usr/bin/python3
"""Per-suite wall time of a ctest run: reads the ctest output (LOG) and the build's test list
(ctest --show-only=json-v1 in BUILD) and prints, per test executable, its tests and the sum of
their times, longest first. Used for docs/ci.md.  tools/suite_times.py BUILD LOG"""
import json
import os
import re
import subprocess
import sys

build, log = sys.argv[1], sys.argv[2]
tests = json.loads(subprocess.run(["ctest", "--show-only=json-v1"], cwd=build, check=True,
                                  capture_output=True, text=True).stdout)["tests"]
suite = {}
for t in tests:
    cmd = t.get("command") or ["?"]
    exe = os.path.basename(cmd[0])
    if exe == "cmake":
        exe = t["name"]
    suite[t["name"]] = exe
times = {}
pat = re.compile(r"Test +#\d+: (.+?) \.{3,}\s*(?:\*+)?(\w+)\s+([0-9.]+) sec")
for line in open(log, errors="replace"):
    m = pat.search(line)
    if m:
        name, _, sec = m.groups()
        exe = suite.get(name, "?")
        n, s = times.get(exe, (0, 0.0))
        times[exe] = (n + 1, s + float(sec))
total = sum(s for _, s in times.values())
print(f"| suite | tests | seconds (sum) | share |\n|---|---:|---:|---:|")
for exe, (n, s) in sorted(times.items(), key=lambda kv: -kv[1][1]):
    print(f"| {exe} | {n} | {s:.1f} | {100 * s / total:.1f} % |")
print(f"| all | {sum(n for n, _ in times.values())} | {total:.1f} | |")
