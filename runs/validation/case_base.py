"""What every validation case of validate.py is built on: the Case it
subclasses and the readers of what a run writes (CSV columns, the frames'
fraction field and particles, probe columns' heights, a mode's fitted frequency)."""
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


def fit_oscillation(t, y, w0):
    """Least-squares fit of one mode's record: y = a + b t + e^(-beta t) (C cos w t +
    S sin w t) + e^(-2 beta t) (C2 cos 2 w t + S2 sin 2 w t), the level's drift and the
    bound second harmonic of a finite wave beside the mode. All of the record weighs in:
    its zero crossings would give the period from the first and the last alone (the mean
    of their differences), each displaced by the noise and the harmonics where the
    record crosses. w within 30 % of w0 and beta by a grid, then refined; the rest is
    linear. Returns (w, beta, amplitude |C + i S|, drift b)."""
    def residual(w, beta):
        e = np.exp(-beta * t)
        m = np.stack([np.ones_like(t), t, e * np.cos(w * t), e * np.sin(w * t),
                      e * e * np.cos(2 * w * t), e * e * np.sin(2 * w * t)], axis=1)
        q = np.linalg.lstsq(m, y, rcond=None)[0]
        return float(np.sum((m @ q - y) ** 2)), q
    # A grid finer than the fit's peak (about a third of w0 wide over three periods).
    best = min((residual(w, b)[0], w, b) for w in np.linspace(0.7 * w0, 1.3 * w0, 61)
               for b in np.linspace(-0.3, 0.5, 17))
    r, w, beta = best
    dw, db = 0.01 * w0, 0.05
    while dw > 1e-7 * w0:  # pattern search, halving its steps where no move helps
        moves = [(residual(w + a, beta + c)[0], w + a, beta + c)
                 for a, c in ((dw, 0), (-dw, 0), (0, db), (0, -db))]
        m = min(moves)
        if m[0] < r:
            r, w, beta = m
        else:
            dw, db = dw / 2, db / 2
    q = residual(w, beta)[1]
    return w, beta, float(np.hypot(q[2], q[3])), float(q[1])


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

