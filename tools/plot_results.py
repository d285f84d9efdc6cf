#!/usr/bin/python3
"""Figures 15-17 of the paper from an experiment's table2.csv (written by `vgrasp experiment`):
success rate, average calculation time and objects removed, per background, methods side by side,
one camera on the left and two on the right, with the 95 % intervals of table2.csv as error bars
(Wilson for the rates, a bootstrap over rounds for the time; bench/intervals.h) where it has them. Run with Debian's /usr/bin/python3 (python3-matplotlib).

usage: tools/plot_results.py RESULTS_DIR   -> RESULTS_DIR/fig15_success.png, fig16_time.png,
                                              fig17_removed.png
"""
import csv
import os
import sys

import matplotlib
matplotlib.use("Agg")  # headless
import matplotlib.pyplot as plt

FIGURES = [
    ("fig15_success.png", "success_rate", "success rate (%)", 100.0, "Fig. 15: success rate"),
    ("fig16_time.png", "avg_calculation_time_s", "calculation time (s)", 1.0,
     "Fig. 16: average calculation time per detection"),
    ("fig17_removed.png", "objects_removed", "objects removed (%)", 100.0,
     "Fig. 17: objects removed"),
]

# The 95 % interval columns of each figure's value (absent in tables written before them).
INTERVAL = {
    "success_rate": ("success_rate_lo95", "success_rate_hi95"),
    "avg_calculation_time_s": ("avg_calculation_time_lo95", "avg_calculation_time_hi95"),
    "objects_removed": ("objects_removed_lo95", "objects_removed_hi95"),
}


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    out = sys.argv[1]
    path = os.path.join(out, "table2.csv")
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        sys.exit(f"plot_results: {path}: {e.strerror}")
    need = {"background", "cameras", "method"} | {c for _, c, _, _, _ in FIGURES}
    if not rows or not need <= set(rows[0]):
        sys.exit(f"plot_results: {path}: expected the columns {sorted(need)}")
    backgrounds = list(dict.fromkeys(r["background"] for r in rows))
    methods = list(dict.fromkeys(r["method"] for r in rows))
    cameras = sorted({int(r["cameras"]) for r in rows})
    for name, col, label, scale, title in FIGURES:
        fig, axes = plt.subplots(1, len(cameras), figsize=(5 * len(cameras), 3.6), squeeze=False)
        for ax, cam in zip(axes[0], cameras):
            width = 0.8 / max(1, len(methods))
            for i, m in enumerate(methods):
                vals, err = [], [[], []]
                for b in backgrounds:
                    r = [x for x in rows if x["background"] == b and x["method"] == m and int(x["cameras"]) == cam]
                    v = scale * float(r[0][col]) if r else 0.0
                    vals.append(v)
                    lo, hi = INTERVAL[col]
                    has = r and r[0].get(lo) not in (None, "") and r[0].get(hi) not in (None, "")
                    err[0].append(max(0.0, v - scale * float(r[0][lo])) if has else 0.0)
                    err[1].append(max(0.0, scale * float(r[0][hi]) - v) if has else 0.0)
                xs = [j + (i - (len(methods) - 1) / 2) * width for j in range(len(backgrounds))]
                ax.bar(xs, vals, width, label=m, yerr=err, capsize=3, ecolor="0.2")
            ax.set_xticks(range(len(backgrounds)))
            ax.set_xticklabels(backgrounds)
            ax.set_ylabel(label)
            ax.set_title(f"{cam} camera{'s' if cam > 1 else ''}")
            ax.legend()
        fig.suptitle(title)
        fig.tight_layout()
        fig.savefig(os.path.join(out, name), dpi=110)
        plt.close(fig)
        print(f"wrote {os.path.join(out, name)}")


if __name__ == "__main__":
    main()
