"""The sloshing case's estimator (runs/validation/case_base.py, fit_oscillation) on
records whose answer is known: a mode at 1.01 w0 decaying at 0.03 1/s, its level
drifting 0.3 mm/s, a bound second harmonic and four higher modes of the tank beside
it (about 3 mm, as the runs' records carry), over the case's 3.5 periods at 150
samples a second. Over 20 records (the higher modes' phases and sizes drawn from a
fixed seed) the fit's w within 0.1 % rms and beta within 0.01 1/s rms, and w at
most half as far off as the zero crossings' the case read before.
    python3 tests/validation/check_fit_oscillation.py SOURCE_DIR
"""
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(sys.argv[1] if len(sys.argv) > 1 else ".", "runs", "validation"))
from case_base import G, fit_oscillation  # noqa: E402
from liquid_cases import Sloshing  # noqa: E402


def mode(m):
    """The case's tank's m-th standing mode's angular frequency (linear theory;
    m = 1 is Sloshing.omega)."""
    k = m * math.pi / Sloshing.L
    return math.sqrt(G * k * math.tanh(k * Sloshing.d))


def zero_crossing_w(t, y):
    """w from the times where y changes sign: pi over their mean spacing."""
    s = np.sign(y)
    i = np.where(s[:-1] * s[1:] < 0)[0]
    z = t[i] - y[i] * (t[i + 1] - t[i]) / (y[i + 1] - y[i])
    return math.pi / np.mean(np.diff(z))


def main():
    w0 = mode(1)
    w, beta = 1.01 * w0, 0.03
    t = np.arange(0, 3.5 * 2 * math.pi / w0, 1 / 150.0)
    rng = np.random.default_rng(7)
    ew, eb, ez = [], [], []
    for _ in range(20):
        y = 0.5 + 3e-4 * t + 0.04 * np.exp(-beta * t) * np.cos(w * t)
        y += 3e-3 * np.exp(-2 * beta * t) * np.cos(2 * w * t + 0.3)
        for m in (2, 3, 4, 5):
            y += 1.5e-3 * rng.uniform(0.5, 1.0) * np.cos(mode(m) * t + rng.uniform(0, 2 * math.pi))
        y -= y.mean()
        fw, fb, _, _ = fit_oscillation(t, y, w0)
        ew.append(fw / w - 1)
        eb.append(fb - beta)
        ez.append(zero_crossing_w(t, y) / w - 1)
    rms = lambda e: math.sqrt(np.mean(np.square(e)))  # noqa: E731
    print("20 records: the fit's w off by %.3f %% rms (worst %.3f %%), beta by %.4f 1/s rms;"
          " the zero crossings' w by %.3f %% rms" % (100 * rms(ew), 100 * max(np.abs(ew)),
                                                      rms(eb), 100 * rms(ez)))
    # Read by the crossings, one seed's run scattered the frequency by about 0.4 %
    # (runs/bench/NOTES.md, 2026-12-25): the estimator may add a quarter of that at
    # most, and must do better than the crossings it replaced.
    if rms(ew) > 1e-3 or rms(eb) > 0.01 or rms(ew) > rms(ez) / 2:
        print("fit_oscillation: FAILED (asked: w within 0.1 % rms and half the crossings', "
              "beta within 0.01 1/s rms)")
        return 1
    print("fit: ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
