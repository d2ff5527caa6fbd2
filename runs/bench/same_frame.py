"""Exit 0 when two frames hold the same particles to the bit: every dataset
under /particles, each particle matched by its id (ranks write in their own
order). Used by same_results.sh."""
import sys

import h5py
import numpy as np


def particles(path):
    with h5py.File(path, "r") as f:
        g = f["particles"]
        order = np.argsort(g["id"][...], kind="stable")
        return {k: g[k][...][order] for k in g}


a, b = particles(sys.argv[1]), particles(sys.argv[2])
same = a.keys() == b.keys() and all(np.array_equal(a[k], b[k]) for k in a)
sys.exit(0 if same else 1)
