#!/usr/bin/env python3
"""Plots of a floe study: for each metric in OUT/study.csv, the error of every
point against its ms/step, the Pareto front (no other point both faster and
more accurate) joined and marked. Writes OUT/<metric>.png.

    python3 scripts/plot_study.py OUT
"""
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

def pareto(points):
    """Indices of the points no other point beats on both time and error."""
    front = []
    for i, (t, e) in enumerate(points):
        beaten = any(t2 <= t and e2 <= e and (t2, e2) != (t, e) for t2, e2 in points)
        if not beaten:
            front.append(i)
    return sorted(front, key=lambda i: points[i][0])


def main(out):
    with open(f"{out}/study.csv") as f:
        rows = list(csv.DictReader(f))
    header = list(rows[0].keys())
    knobs = header[1:header.index("status")]
    rows = [r for r in rows if r["status"] == "ok"]  # failed points have no errors to plot
    metrics = header[header.index("ms_per_step") + 1:]
    for m in metrics:
        taken = [r for r in rows if not math.isnan(float(r[m]))]  # nan: not taken there
        if not taken:
            continue
        pts = [(float(r["ms_per_step"]), float(r[m])) for r in taken]
        fig, ax = plt.subplots(figsize=(6.4, 4.4), dpi=120)
        ax.scatter([p[0] for p in pts], [p[1] for p in pts], color="tab:blue", zorder=3)
        for r, (t, e) in zip(taken, pts):
            label = ", ".join(f"{k.split('.')[-1]}={r[k]}" for k in knobs)
            ax.annotate(label, (t, e), fontsize=6, xytext=(3, 3), textcoords="offset points")
        front = pareto(pts)
        ax.plot([pts[i][0] for i in front], [pts[i][1] for i in front], color="tab:red",
                marker="o", mfc="none", ms=10, label="Pareto front", zorder=2)
        if all(p[1] > 0 for p in pts):
            ax.set_yscale("log")
        ax.set_xlabel("ms per step")
        ax.set_ylabel(m)
        ax.set_title(f"{m}: error against cost")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(f"{out}/{m}.png")
        plt.close(fig)
        print(f"wrote {out}/{m}.png")


if __name__ == "__main__":
    main(sys.argv[1])
