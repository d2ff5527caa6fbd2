#!/usr/bin/env python3
"""Plots of a floe study: for each metric in OUT/study.csv, the error of every
point against its ms/step. The first point is the base; every other point is
labelled by the knob it changed from the base and that knob's value, one colour
per knob (the legend names them), the base marked by a star, the Pareto front
(no other point both faster and more accurate) joined. Axes are logarithmic
where the values span more than a decade. Writes OUT/<metric>.png.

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


def changed(row, base, knobs):
    """The knobs where a point differs from the base, as (short name, value)."""
    return [(k.split(".")[-1], row[k]) for k in knobs if row[k] != base[k]]


def place_labels(fig, ax, labels):
    """Writes each (x, y, text, colour) beside its point, moved up or down in
    steps of a line where it would cover a label already written."""
    fig.canvas.draw()
    taken = []
    for x, y, text, col in sorted(labels, key=lambda l: (l[1], l[0])):
        px, py = ax.transData.transform((x, y))
        w, hgt = 5.2 * len(text) + 4, 10
        for k in range(12):
            dy = 3 + (k + 1) // 2 * hgt * (1 if k % 2 else -1) if k else 3
            box = (px + 4, py + dy, px + 4 + w, py + dy + hgt)
            if not any(b[0] < box[2] and box[0] < b[2] and b[1] < box[3] and box[1] < b[3] for b in taken):
                break
        taken.append(box)
        ax.annotate(text, (x, y), fontsize=7, xytext=(4, dy * 72 / fig.dpi), textcoords="offset points",
                    color=col, annotation_clip=True)


def spans_decades(values):
    pos = [v for v in values if v > 0]
    return len(pos) == len(values) and max(pos) / min(pos) > 10


def main(out):
    with open(f"{out}/study.csv") as f:
        rows = list(csv.DictReader(f))
    header = list(rows[0].keys())
    knobs = header[1:header.index("status")]
    base = rows[0]
    rows = [r for r in rows if r["status"] == "ok"]  # failed points have no errors to plot
    metrics = header[header.index("ms_per_step") + 1:]
    names = sorted({c[0] for r in rows for c in changed(r, base, knobs)})
    colour = {n: plt.cm.tab10(i % 10) for i, n in enumerate(names)}
    for m in metrics:
        taken = [r for r in rows if not math.isnan(float(r[m]))]  # nan: not taken there
        if not taken:
            continue
        pts = [(float(r["ms_per_step"]), float(r[m])) for r in taken]
        fig, ax = plt.subplots(figsize=(9, 4.8), dpi=110, constrained_layout=True)
        front = pareto(pts)
        ax.plot([pts[i][0] for i in front], [pts[i][1] for i in front], color="0.6", lw=1.2,
                ls="--", label="Pareto front", zorder=1)
        seen, labels = set(), []
        for r, (t, e) in zip(taken, pts):
            c = changed(r, base, knobs)
            if not c:  # the base point
                ax.scatter([t], [e], marker="*", s=180, color="black", zorder=4, label="base")
                continue
            knob = c[0][0]
            ax.scatter([t], [e], color=colour[knob], s=40, zorder=3,
                       label=None if knob in seen else knob)
            seen.add(knob)
            labels.append((t, e, ", ".join(v for _, v in c), colour[knob]))
        if spans_decades([p[1] for p in pts]):
            ax.set_yscale("log")
        if spans_decades([p[0] for p in pts]):
            ax.set_xscale("log")
        ax.margins(x=0.12, y=0.15)
        place_labels(fig, ax, labels)
        ax.set_xlabel("ms per step")
        ax.set_ylabel(m)
        ax.set_title(f"{m} against cost; each point changes one knob of the base\n"
                     + "base: " + ", ".join(f"{k.split('.')[-1]} = {base[k]}" for k in knobs),
                     fontsize=9)
        ax.grid(True, alpha=0.3, which="both")
        ax.legend(fontsize=7, loc="center left", bbox_to_anchor=(1.01, 0.5), frameon=False)
        fig.savefig(f"{out}/{m}.png")
        plt.close(fig)
        print(f"wrote {out}/{m}.png")


if __name__ == "__main__":
    main(sys.argv[1])
