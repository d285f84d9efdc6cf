#!/usr/bin/env python3
"""Where an experiment's wall time went, from its folder's timings.jsonl (one line per trial).

    tools/time_split.py FOLDER WALL_SECONDS JOBS

Prints the worker time (JOBS x WALL_SECONDS) split into detection (steps I-VII), execution (the
simulated attempt, wall clock) and the rest (building and settling the worlds, rendering the
cameras, the background model, writing the logs), with the detection's median per detector.
The timings cover every trial in the folder: after a resumed run, also the earlier runs' trials.
"""
import json
import statistics
import sys


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__.strip().splitlines()[2].strip())
    folder, wall, jobs = sys.argv[1], float(sys.argv[2]), int(sys.argv[3])
    if wall <= 0 or jobs <= 0:
        sys.exit("time_split.py: WALL_SECONDS and JOBS must be positive")
    path = folder + "/timings.jsonl"
    det, exe, per = 0.0, 0.0, {}
    with open(path) as f:
        for n, line in enumerate(f, 1):
            try:
                t = json.loads(line)
                # A trial without a grasp to execute has no execution time.
                d, e = float(t["seconds_detection"]), float(t.get("seconds_execution_wall", 0))
                key = (t["stage"]["detector"], int(t["stage"]["cameras"]))
            except (ValueError, KeyError, TypeError) as err:
                sys.exit(f"{path}:{n}: not a timing record ({err})")
            det += d
            exe += e
            per.setdefault(key, []).append(d)
    worker = wall * jobs
    rest = worker - det - exe
    print(f"time split: {jobs} workers x {wall:.0f} s wall = {worker:.0f} worker-s: "
          f"detection {det:.0f} s ({100 * det / worker:.0f} %), "
          f"execution {exe:.0f} s ({100 * exe / worker:.0f} %), "
          f"set-up and the rest {rest:.0f} s ({100 * rest / worker:.0f} %)")
    for (name, cams), v in sorted(per.items()):
        print(f"  detection {name}, {cams} camera(s): median {statistics.median(v):.3f} s "
              f"over {len(v)} detections (two workers share the two cores)")


if __name__ == "__main__":
    main()
