#!/usr/bin/env python3
"""docs/scaling.md's model of a step on a cluster, from its named inputs: the bytes
and rounds a rank sends per step (counts that match runs to the round,
runs/bench/halo_bytes.sh), the cost of a round measured on the GPU
(runs/bench/gpu_round_parts.sh), the links' bandwidths (vendors' figures) and the
compute a rank does (runs/bench/gpu_issue44.sh). Prints the two tables the page
shows and writes them to runs/bench/results/scaling_model.md.

    python3 runs/bench/scaling_model.py
"""
import os

N = 128  # cells a side of a rank's box (4.2M particles a rank)
COMPUTE_MS = 9.0  # a step's compute: 8.55 ms measured on one H200 at 128^3, taken as 9
GATHER_CELLS = 8192  # pressure.gather_cells: the V-cycle's first level gathered onto every rank
ITERATIONS = 11.8  # CG iterations a step, pressure and density solves together
# A step's allreduces (the run summary's count, 64^3 dam break on 2 x 2 x 2): one an
# iteration for CG's dots and one for the gathered level's allgather, and a few a step.
ALLREDUCES = 29

# Bytes a rank sends a step, in units of n^2 (docs/scaling.md lists each round).
LARGE_ROUNDS = 1131  # p2g in and out, the level set, the potential, the pressure, the extrapolation
SOLVER_PER_ITERATION = 88  # the product's face layer and the levels' rounds, in floats
# The once-a-solve rounds: the coarse levels' marks and couplings (both solves) and
# the first residual's face round (the pressure's: the density solve starts from 0).
SOLVER_ONCE_A_STEP = 152

# A round's cost on the GPU side, 1 KB each way, one process alone on an H200
# (results/round_parts_triggered_NVIDIA_H200.md), and an HDR message's latency.
ROUND_MAPPED_US = 20.1
ROUND_SIGNALLED_US = 15.4
HDR_LATENCY_US = 1.5
# (name, network GB/s, PCIe GB/s or None where no staging, us a round, us an allreduce)
LINKS = [
    ("staged across nodes (signalled: a GPU a rank)", 25.0, 25.0,
     ROUND_SIGNALLED_US + HDR_LATENCY_US, 10.0),
    ("staged, synchronized (ranks sharing a GPU)", 25.0, 25.0, ROUND_MAPPED_US + HDR_LATENCY_US,
     10.0),
    ("CUDA-aware across nodes", 25.0, None, ROUND_MAPPED_US + HDR_LATENCY_US, 10.7),
    ("NVLink node", 300.0, None, ROUND_MAPPED_US + 1.0, 4.0),
]
GPU_COUNTS = [8, 64, 512, 1024]


def levels_across(gpus):
    """d: the V-cycle's levels on the ranks' boxes, those above the first of at
    most GATHER_CELLS cells over all ranks."""
    d, side = 0, N
    while gpus * side ** 3 > GATHER_CELLS and side > 1:
        d, side = d + 1, side // 2
    return d


def rounds(d, per_level=2):
    """A step's rounds: 5 large ones, the pressure solve's 2 + d and the
    density solve's 1 + d once a solve (it starts from 0: no first residual's
    round), and 1 + 2 d an iteration (the product's, and a V-cycle level's two:
    the residual's ghosts on the way down, the prolonged correction's on the
    way up)."""
    return 5 + (2 + d) + (1 + d) + ITERATIONS * (1 + per_level * d)


def step_bytes():
    return (LARGE_ROUNDS + SOLVER_PER_ITERATION * ITERATIONS + SOLVER_ONCE_A_STEP) * N * N


def communication_ms(link, d, overlap_large=False, per_level=2):
    """overlap_large: the large rounds' staging copies overlapped with their
    network transfer (neither built: what-ifs for the levers' table)."""
    _, net, pcie, round_us, allreduce_us = link
    mb = step_bytes() / 1e6
    staged_mb = mb - (LARGE_ROUNDS * N * N / 1e6 if overlap_large else 0.0)
    ms = mb / net + (staged_mb / pcie if pcie else 0.0)
    return ms + rounds(d, per_level) * round_us / 1e3 + ALLREDUCES * allreduce_us / 1e3


def main():
    d64 = levels_across(64)
    lines = ["# docs/scaling.md's model of a step on a cluster", "",
             "`python3 runs/bench/scaling_model.py`: n = %d a rank, compute %.1f ms a step, "
             "%.1f CG iterations, %d allreduces; %.1f MB a step (%d n^2)." % (
                 N, COMPUTE_MS, ITERATIONS, ALLREDUCES, step_bytes() / 1e6, step_bytes() // (N * N)),
             "", "At 64 GPUs (d = %d, %.0f rounds a step):" % (d64, rounds(d64)), "",
             "| link | us a round | communication ms | efficiency |", "|---|---|---|---|"]
    for link in LINKS:
        c = communication_ms(link, d64)
        lines.append("| %s | %.1f | %.2f | %.0f %% |" % (link[0], link[3], c,
                                                          100 * COMPUTE_MS / (COMPUTE_MS + c)))
    lines += ["", "By the GPU count (the NVLink node's row at 8 GPUs only):", "",
              "| GPUs | d | rounds a step | " + " | ".join(l[0] for l in LINKS) + " |",
              "|---|---|---|" + "---|" * len(LINKS)]
    for gpus in GPU_COUNTS:
        d = levels_across(gpus)
        cells = []
        for link in LINKS:
            if link[0] == "NVLink node" and gpus > 8:
                cells.append("—")
                continue
            c = communication_ms(link, d)
            cells.append("%.0f %%" % (100 * COMPUTE_MS / (COMPUTE_MS + c)))
        lines.append("| %d | %d | %.0f | %s |" % (gpus, d, rounds(d), " | ".join(cells)))
    staged = LINKS[0]
    lines += ["", "What the levers not built would give, staged across nodes at 64 GPUs (the same "
              "inputs; the large rounds' copies overlapped with their network time where the "
              "link's PCIe and network rates are alike, and one V-cycle round a level):", "",
              "| lever | rounds a step | communication ms | efficiency |", "|---|---|---|---|"]
    for name, overlap, per_level in [("as built", False, 2),
                                     ("large rounds' copies overlapped", True, 2),
                                     ("one V-cycle round a level", False, 1),
                                     ("both", True, 1)]:
        c = communication_ms(staged, d64, overlap, per_level)
        lines.append("| %s | %.0f | %.2f | %.0f %% |" % (name, rounds(d64, per_level), c,
                                                         100 * COMPUTE_MS / (COMPUTE_MS + c)))
    text = "\n".join(lines) + "\n"
    print(text, end="")
    out = os.path.join(os.path.dirname(os.path.abspath(__file__)), "results", "scaling_model.md")
    with open(out, "w") as f:
        f.write(text)


if __name__ == "__main__":
    main()
