#!/usr/bin/python3
"""The recall of the detector's filters: of the grasps that lift (the physics label of
`vgrasp training-data`, on step IV's collision-free hands), how many each step removes.

Every example of a training-data file records, besides its label, what each later step would
decide for it: step IV's clearance tests (approach_blocked, closing_on_background), step V's
key-point verdict (keypoints; paper §3.1) and V_g (visibility; paper §3.2, threshold 0.9), and
step VII's feasibility (reach_failure: the first test that failed, 0 = reachable). With
--palm-sight the key points are judged as with the experiment's --palm-sight (keypoints_sight:
the palm key point also passes where a camera saw past it). Generate the file without
--clearance, so that the clearance tests' own recall is measured too. Prints Markdown tables per background and camera count:

  - "in order": the steps as the vcloud detector applies them (clearance, key points, V_g,
    reach); for each, the candidates that reach it, how many it removes, and of the liftable ones
    that reach it, how many it removes (the step's loss of good grasps);
  - "alone": each test applied to every collision-free hand: the share of all liftable grasps
    it keeps (its recall) and the share of all candidates it removes.

Run with Debian's /usr/bin/python3 (python3-h5py, python3-numpy).
"""
import argparse
import sys

import h5py
import numpy as np

BACKGROUNDS = {0: "steps", 1: "pillars", 2: "table top"}  # SceneConfig::Background::Type
KEYPOINTS = ["pass", "palm not visible", "palm too close", "finger not visible"]
REACH = ["reachable", "fingertips below the table", "no IK for the grasp pose", "too near a joint limit",
         "no IK along the approach", "no IK along the lift"]  # sim/training_data.h, kReachFailures


def load(paths, palm_sight):
    need = ["label_physics", "background", "cameras", "approach_blocked", "closing_on_background",
            "keypoints_sight" if palm_sight else "keypoints", "visibility", "reach_failure", "hand_pose"]
    out = {k: [] for k in need}
    for path in paths:
        try:
            with h5py.File(path, "r") as f:
                for k in need:
                    out[k].append(f[k][:])
        except (OSError, KeyError) as e:
            sys.exit(f"filter_recall: {path}: not a training-data file with the filters' verdicts ({e})")
    d = {k: np.concatenate(v) for k, v in out.items()}
    if palm_sight:
        d["keypoints"] = d.pop("keypoints_sight")
    keep = d["label_physics"] >= 0
    return {k: v[keep] for k, v in d.items()}


def steps(d, min_visibility):
    """The removal mask of each step, in the vcloud detector's order."""
    return [
        ("clearance: approach swept", d["approach_blocked"] == 1),
        ("clearance: closing on the background", d["closing_on_background"] > 0),
        ("key points (§3.1)", d["keypoints"] != 0),
        (f"V_g < {min_visibility:g} (§3.2)", d["visibility"] < min_visibility),
        ("reach (step VII)", d["reach_failure"] != 0),
    ]


def pct(a, b):
    return f"{100.0 * a / b:.1f} %" if b else "-"


def table(d, title, min_visibility):
    good = d["label_physics"] == 1
    n, ng = len(good), int(good.sum())
    print(f"### {title}: {n} collision-free hands, {ng} lift ({pct(ng, n)})\n")
    print("| step | reach it | removed | liftable reaching it | liftable removed |")
    print("|---|---:|---:|---:|---:|")
    alive = np.ones(n, bool)
    for name, rm in steps(d, min_visibility):
        into, into_good = int(alive.sum()), int((alive & good).sum())
        gone, gone_good = int((alive & rm).sum()), int((alive & rm & good).sum())
        print(f"| {name} | {into} | {gone} | {into_good} | {gone_good} ({pct(gone_good, into_good)}) |")
        alive &= ~rm
    print(f"| **left for the classifier** | {int(alive.sum())} | | {int((alive & good).sum())} "
          f"({pct(int((alive & good).sum()), ng)} of the liftable) | |\n")
    print("| test alone | keeps of the liftable (recall) | removes of all |")
    print("|---|---:|---:|")
    for name, rm in steps(d, min_visibility):
        print(f"| {name} | {pct(int((good & ~rm).sum()), ng)} | {pct(int(rm.sum()), n)} |")
    # Why reach removes what it does: by the approach direction's elevation (the hand's x axis;
    # -1 = straight down) and by its direction away from the arm's base (world x, y).
    approach = d["hand_pose"][:, 0:3, 0]
    down = -approach[:, 2]
    print("\n| approach | hands | reachable | liftable | liftable and reachable |")
    print("|---|---:|---:|---:|---:|")
    for lo, hi, name in ((0.9, 1.01, "from above (within 26° of straight down)"),
                         (0.5, 0.9, "steep (26-60° from down)"), (0.0, 0.5, "shallow (60-90°)"),
                         (-1.01, 0.0, "from below the horizontal")):
        sel = (down >= lo) & (down < hi)
        r = d["reach_failure"] == 0
        print(f"| {name} | {int(sel.sum())} | {pct(int((sel & r).sum()), int(sel.sum()))} | "
              f"{int((sel & good).sum())} | {int((sel & good & r).sum())} |")
    rf = d["reach_failure"]
    print("\nreach failures of all / of the liftable: " + ", ".join(
        f"{REACH[k]} {int((rf == k).sum())} / {int((good & (rf == k)).sum())}" for k in range(1, len(REACH))))
    kp = d["keypoints"]
    print("\nkey-point verdicts of the liftable: " + ", ".join(
        f"{KEYPOINTS[k]} {int((good & (kp == k)).sum())}" for k in range(len(KEYPOINTS))) + "\n")


def summary(groups, min_visibility):
    """One row per group: the liftable grasps each step removes, in order, of those reaching it."""
    names = [n for n, _ in steps(groups[0][1], min_visibility)]
    print("| setting | hands | lift | " + " | ".join(names) + " | liftable left |")
    print("|---|---:|---:|" + "---:|" * (len(names) + 1))
    for title, d in groups:
        good = d["label_physics"] == 1
        alive = np.ones(len(good), bool)
        cells = []
        for _, rm in steps(d, min_visibility):
            into_good, gone_good = int((alive & good).sum()), int((alive & rm & good).sum())
            cells.append(f"{gone_good} of {into_good} ({pct(gone_good, into_good)})")
            alive &= ~rm
        left = int((alive & good).sum())
        print(f"| {title} | {len(good)} | {int(good.sum())} | " + " | ".join(cells) +
              f" | {left} ({pct(left, int(good.sum()))}) |")
    print()


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--data", nargs="+", required=True, help="HDF5 files of `vgrasp training-data` (without --clearance)")
    ap.add_argument("--summary", action="store_true", help="the one-table summary only")
    ap.add_argument("--palm-sight", action="store_true",
                    help="key points with the palm's line-of-sight extension (keypoints_sight)")
    ap.add_argument("--min-visibility", type=float, default=0.9, help="V_g threshold (paper §3.2: 0.9)")
    a = ap.parse_args()
    d = load(a.data, a.palm_sight)
    if len(d["label_physics"]) == 0:
        sys.exit("filter_recall: no labelled examples")
    groups = []
    for cams in (1, 2):
        for code, name in BACKGROUNDS.items():
            sel = (d["background"] == code) & (d["cameras"] == cams)
            if sel.any():
                groups.append((f"{name}, {cams} camera{'s' if cams > 1 else ''}",
                               {k: v[sel] for k, v in d.items()}))
    groups.append(("all", d))
    print("Liftable grasps each step removes, in the vcloud detector's order, of those reaching it\n")
    summary(groups, a.min_visibility)
    if a.summary:
        return
    for title, g in [groups[-1]] + groups[:-1]:
        table(g, title, a.min_visibility)


if __name__ == "__main__":
    main()
