"""What every validation case of validate.py is built on: the Case it
subclasses and the readers of what a run writes (CSV columns, the frames'
fraction field and particles, probe columns' heights, zero crossings)."""
import os

import numpy as np


G = 9.81


def read_csv(path):
    """A CSV's columns by name, as arrays."""
    with open(path) as f:
        names = f.readline().strip().split(",")
        rows = [line.strip().split(",") for line in f if line.strip()]
    data = np.array(rows, dtype=float).reshape(len(rows), len(names))
    return {n: data[:, i] for i, n in enumerate(names)}


def frame_fields(out):
    """(time, fraction field z-y-x) of every frame of a run that wrote fields."""
    import h5py
    frames = sorted(os.listdir(os.path.join(out, "frames")))
    res = []
    for name in frames:
        with h5py.File(os.path.join(out, "frames", name), "r") as f:
            if "fields" in f:
                res.append((float(f.attrs["time"]), np.array(f["fields/fraction"])))
    return res


def frame_particles(out, *names):
    """(time, [particles/<name> of each name]) of every frame in order, one frame
    read at a time (a generator: the frames of a fine run need not fit at once)."""
    import h5py
    for frame in sorted(os.listdir(os.path.join(out, "frames"))):
        with h5py.File(os.path.join(out, "frames", frame), "r") as f:
            yield float(f.attrs["time"]), [np.array(f["particles/" + n]) for n in names]


def column_heights(probe, name, count, h):
    """Liquid height [m] of a vertical probe line of `count` cell centres: h times
    the sum of the cells' fractions, each capped at 1 (FLIP bunching reads above 1)."""
    f = np.stack([probe["%s_%d_fraction" % (name, c)] for c in range(count)], axis=1)
    return h * np.minimum(f, 1.0).sum(axis=1)


def zero_crossings(t, y):
    """Times where y changes sign, linearly interpolated."""
    s = np.sign(y)
    i = np.where(s[:-1] * s[1:] < 0)[0]
    return t[i] - y[i] * (t[i + 1] - t[i]) / (y[i + 1] - y[i])


class Case:
    """A validation case: scene(n) at resolution n, analyse(out, n) -> dict with
    value, reference and error (relative), plus anything the plot wants."""
    name = ""
    title = ""
    reference = ""
    quantity = ""
    resolutions = []
    threshold = 0.05  # at the coarsest resolution, what CI holds it to
    unit = ""
    note = ""

    def h(self, n):
        raise NotImplementedError

