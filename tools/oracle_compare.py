#!/usr/bin/python3
"""Sets Table 2 runs that differ only in their step VI scorer side by side with the paper's Table 2
(success rate; objects removed; share reaching the scorer), from each folder's table2.csv (written
by `vgrasp experiment` / `vgrasp table2`). Used for bench/ORACLE.md.

usage: tools/oracle_compare.py LABEL=DIR [LABEL=DIR ...]
"""
import csv
import os
import sys

# Paper Table 2 (seed 000): success rate and objects removed, per background x cameras x method.
PAPER = {
    ("steps", 1, "vcloud"): (82.4, 75.0), ("steps", 1, "gpd"): (62.0, 62.0),
    ("steps", 2, "vcloud"): (85.3, 81.0), ("steps", 2, "gpd"): (80.8, 80.0),
    ("pillars", 1, "vcloud"): (83.0, 78.0), ("pillars", 1, "gpd"): (77.8, 77.0),
    ("pillars", 2, "vcloud"): (82.5, 80.0), ("pillars", 2, "gpd"): (80.6, 79.0),
    ("tabletop", 1, "vcloud"): (83.9, 78.0), ("tabletop", 1, "gpd"): (79.8, 79.0),
    ("tabletop", 2, "vcloud"): (85.4, 82.0), ("tabletop", 2, "gpd"): (84.5, 82.0),
}


def load(path):
    rows = {}
    with open(os.path.join(path, "table2.csv")) as f:
        for r in csv.DictReader(f):
            rows[(r["background"], int(r["cameras"]), r["method"])] = r
    return rows


def main():
    if len(sys.argv) < 2 or any("=" not in a for a in sys.argv[1:]):
        sys.exit(__doc__)
    runs = [(a.split("=", 1)[0], load(a.split("=", 1)[1])) for a in sys.argv[1:]]
    keys = [k for k in PAPER if any(k in rows for _, rows in runs)]

    def cell(rows, k, field, scale=100.0):
        r = rows.get(k)
        if r is None:
            return "–"
        return "%.1f %%" % (scale * float(r[field]))

    head = ["background", "cameras", "method"]
    head += ["success: " + n for n, _ in runs] + ["success: paper"]
    head += ["removed: " + n for n, _ in runs] + ["removed: paper"]
    head += ["attempts: " + n for n, _ in runs]
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for k in keys:
        row = [k[0], str(k[1]), k[2]]
        row += [cell(rows, k, "success_rate") for _, rows in runs] + ["%.1f %%" % PAPER[k][0]]
        row += [cell(rows, k, "objects_removed") for _, rows in runs] + ["%.1f %%" % PAPER[k][1]]
        row += [rows[k]["attempts"] if k in rows else "–" for _, rows in runs]
        print("| " + " | ".join(row) + " |")


if __name__ == "__main__":
    main()
