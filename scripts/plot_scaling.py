#!/usr/bin/env python3
"""Parallel efficiency against ranks from the tables runs/bench/scaling.sh
writes: weak efficiency t(1) / t(N) (the same work per rank), strong efficiency
t(1) / (N t(N)) (the same scene), one line per run name of each table. The
model's weak-scaling prediction from docs/scaling.md can be drawn beside them
(--model N:E,N:E,...). Writes the PNG named by --out.

    python3 scripts/plot_scaling.py TABLE.md [TABLE.md ...] --out docs/scaling_efficiency.png
"""
import argparse
import re

import matplotlib
import matplotlib.ticker

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_table(path):
    """{run name: [(ranks, ms/step)]} and the device line of one scaling table."""
    runs, device, backend = {}, "", ""
    with open(path) as f:
        for line in f:
            if line.startswith("Device:"):
                device = line.split(";")[0][len("Device:"):].strip()
                m = re.search(r"Backend (\w+)", line)
                backend = m.group(1) if m else ""
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            if len(cells) < 4 or not cells[1].isdigit():
                continue
            try:
                runs.setdefault(cells[0], []).append((int(cells[1]), float(cells[3])))
            except ValueError:
                continue  # a failed row
    return runs, device, backend


def efficiency(name, rows):
    """(ranks, efficiency) against the run's 1-rank row."""
    rows = sorted(rows)
    if not rows or rows[0][0] != 1:
        return []
    t1 = rows[0][1]
    weak = name.startswith("weak")
    return [(n, t1 / t if weak else t1 / (n * t)) for n, t in rows]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("tables", nargs="+")
    ap.add_argument("--out", required=True)
    ap.add_argument("--model", default="", help="weak-scaling prediction as N:E,N:E")
    a = ap.parse_args()
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for path in a.tables:
        runs, device, backend = read_table(path)
        for name, rows in runs.items():
            e = efficiency(name, rows)
            if len(e) < 2:
                continue
            ax.plot([n for n, _ in e], [100 * v for _, v in e], "o-" if name.startswith("weak") else "s--",
                    label=f"{name}, {backend} on {device}")
    if a.model:
        pts = [tuple(float(v) for v in p.split(":")) for p in a.model.split(",")]
        ax.plot([n for n, _ in pts], [100 * e for _, e in pts], "k:", label="model: weak, GPUs (docs/scaling.md)")
    ax.set_xscale("log", base=2)
    ax.xaxis.set_major_formatter(matplotlib.ticker.ScalarFormatter())
    ax.set_xlabel("ranks")
    ax.set_ylabel("parallel efficiency, %")
    ax.set_ylim(0, 110)
    ax.axhline(100, color="0.8", lw=0.8)
    ax.grid(True, which="both", color="0.92")
    ax.legend(fontsize=8, loc="lower left")
    ax.set_title("floe: weak (same work per rank) and strong (same scene) scaling")
    fig.tight_layout()
    fig.savefig(a.out, dpi=120)
    print("wrote", a.out)


if __name__ == "__main__":
    main()
