#!/usr/bin/env python3
"""Tiles PNG pictures into one contact sheet with a title under each.

    python3 scripts/contact_sheet.py OUT.png TITLE=PICTURE.png ...
"""
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402


def main(out, items):
    cols = 3
    rows = math.ceil(len(items) / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(4.8 * cols, 3.0 * rows), dpi=110)
    for ax in axes.flat:
        ax.axis("off")
    for ax, item in zip(axes.flat, items):
        title, path = item.split("=", 1)
        ax.imshow(mpimg.imread(path))
        ax.set_title(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(out)
    print(f"wrote {out}")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2:])
