#!/usr/bin/env python3
"""floe against theory: every case is a scene with a known answer, run at two or
three resolutions, its error against the formula, the observed order and a plot.

  validate.py FLOE [--coarse] [--cases a,b] [--ranks N] [--backend B]
                   [--work DIR] [--doc docs/validation.md]

--coarse   each case at its coarsest resolution only; exits 1 when a case's
           error passes its threshold (what CI runs, `ctest -R validation`).
--reuse    analyse the runs already under --work instead of running them again.
--main-only  each case's own scene, not its variants (runs/bench/seeds.sh).
--resolutions N,M  these resolutions in place of each case's own (a finer one checks
           a case's convergence: one case at a time then).
--scenes-only  writes each run's scene under --work and stops: another machine runs
           them (runs/bench/gpu_cases.sh), and --reuse then analyses what came back.
Without it every resolution runs, and docs/validation.md and its plots
(docs/validation/*.png) are rewritten from the results.

Reads what a run writes (probes.csv, bodies.csv, diagnostics.csv, the frames'
grid fields); needs numpy, h5py and matplotlib (Debian: python3-numpy,
python3-h5py, python3-matplotlib).
"""
import argparse
import math
import os
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
# The cases' modules (and scene_cases, which builds on this module's names).
from case_base import G, Case, column_heights, read_csv  # noqa: E402,F401
from liquid_cases import DamBreak, Floating, RayleighTaylor, Sloshing, Torricelli  # noqa: E402
from spin_heat_cases import DropAtRest, HeatSlab, HeatSphere, LiquidSpin, Spin  # noqa: E402
import scene_cases  # noqa: E402  (sources, sinks, open faces, mesh obstacles: built on this module's Case)

CASES = [Sloshing(), DamBreak(), Torricelli(), RayleighTaylor(), Floating(), Spin(), LiquidSpin(),
         HeatSlab(), HeatSphere(), DropAtRest()]
CASES += scene_cases.cases(sys.modules[__name__])


# --- running -----------------------------------------------------------------

def run_case(args, case, n, variant=None):
    tag = "%s_%d%s" % (case.name, n, "_" + "_".join(variant) if variant else "")
    work = os.path.join(args.work, tag)
    os.makedirs(work, exist_ok=True)
    scene = os.path.join(work, "scene.yaml")
    with open(scene, "w") as f:
        f.write(case.scene(n, variant) if variant else case.scene(n))
    out = os.path.join(work, "out")
    if args.scenes_only:
        print("%s: %s" % (case.name, work))
        return None
    cmd = [args.floe, "run", scene, "--quiet", "--out", out]
    if args.backend:
        cmd += ["--backend", args.backend]
    for kv in args.set:
        cmd += ["--set", kv]
    if args.ranks > 1:
        cmd = ["mpirun", "-n", str(args.ranks)] + cmd
    t0 = time.time()
    reuse = args.reuse and os.path.exists(os.path.join(out, "diagnostics.csv"))
    if not reuse:
        with open(os.path.join(work, "run.log"), "w") as log:
            rc = subprocess.call(cmd, stdout=log, stderr=subprocess.STDOUT)
        if rc != 0:
            raise RuntimeError("%s: floe exited %d (see %s/run.log)" % (tag, rc, work))
    r = case.analyse(out, n)
    r["seconds"] = time.time() - t0
    return r


def order(runs, case):
    """Observed order from the two finest resolutions, log(e1/e2) / log(h1/h2),
    as text; a dash where the errors do not fall from grid to grid."""
    errs = [r["error"] for _, r in runs]
    if len(runs) < 2 or min(errs) <= 0 or any(b >= a for a, b in zip(errs, errs[1:])):
        return "-"
    (n1, r1), (n2, r2) = runs[-2], runs[-1]
    return "%.2f" % (math.log(r1["error"] / r2["error"]) / math.log(case.h(n1) / case.h(n2)))


def cell(text):
    """Text for a markdown table cell (a bar would end the cell)."""
    return str(text).replace("|", "\\|")


def fmt_err(case, e):
    return ("%.2f %s" % (e, case.unit)) if case.unit else ("%.1f %%" % (100 * e))


def write_doc(args, results):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    docdir = os.path.dirname(os.path.abspath(args.doc))
    figdir = os.path.join(docdir, "validation")
    os.makedirs(figdir, exist_ok=True)
    lines = ["# Validation against theory", "",
             "Every case below is a scene whose answer a formula gives, run at two or three",
             "resolutions by `runs/validation/validate.py` (which wrote this page and its plots);",
             "CI runs each at its coarsest resolution and fails when the error passes the",
             "threshold in the last column. Errors are relative to the reference unless a unit is",
             "given; the observed order is log(e1/e2)/log(h1/h2) of the two finest resolutions.",
             "", "Run: %s, %s, %d rank(s)." % (args.device, args.backend or "default backend", args.ranks), "",
             "| case | reference | quantity | floe (finest) | reference value | error per resolution | observed order | below 5 % from | CI threshold |",
             "|---|---|---|---|---|---|---|---|---|"]
    for case, runs, variants in results:
        errs = ", ".join("%s: %s" % (n, fmt_err(case, r["error"])) for n, r in runs)
        below = next((str(n) for n, r in runs if r["error"] < 0.05), "not reached")
        if case.unit:
            below = next((str(n) for n, r in runs if r["error"] < 0.5), "not reached") + " (0.5 cell)"
        fin = runs[-1][1]
        lines.append("| %s | %s | %s | %.4g | %.4g | %s | %s | %s | %s |" % (
            cell(case.title), cell(case.reference), cell(case.quantity), fin["value"], fin["reference"],
            errs, order(runs, case), below, fmt_err(case, case.threshold)))
    reached = [c.title for c, runs, _ in results
               if any(r["error"] < (0.5 if c.unit else 0.05) for _, r in runs)]
    missed = [c.title for c, runs, _ in results if c.title not in reached]
    lines += ["", "%d of %d cases come within 5 %% (half a cell for the drift) at the grids run%s" % (
        len(reached), len(results), "; these do not: " + "; ".join(missed) + "." if missed else "."), ""]
    for case, runs, variants in results:
        fig, ax = plt.subplots(figsize=(8, 3.6), constrained_layout=True)
        case.plot(ax, runs)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="best")
        ax.set_title(case.title, fontsize=10)
        fig.savefig(os.path.join(figdir, case.name + ".png"), dpi=110)
        plt.close(fig)
        lines += ["## " + case.title, ""]
        lines.append("Resolutions (cells): %s; %s." % (
            ", ".join(str(n) for n, _ in runs),
            "; ".join("%s: %s" % (n, r["extra"]) for n, r in runs if r["extra"])) if any(
            r["extra"] for _, r in runs) else "Resolutions (cells): %s." % ", ".join(str(n) for n, _ in runs))
        if variants:
            lines.append("")
        for variant, vr in variants:
            lines.append("- %s: %s." % (" / ".join(variant), "; ".join(
                "%s cells: error %s, %s" % (n, fmt_err(case, r["error"]), r["extra"]) for n, r in vr)))
        if case.note:
            lines += ["", case.note]
        lines += ["", "![%s](validation/%s.png)" % (case.name, case.name), ""]
    with open(args.doc, "w") as f:
        f.write("\n".join(lines))
    print("written: %s and %s/*.png" % (args.doc, figdir))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("floe")
    ap.add_argument("--coarse", action="store_true")
    ap.add_argument("--cases", default="")
    ap.add_argument("--ranks", type=int, default=1)
    ap.add_argument("--backend", default="")
    ap.add_argument("--set", action="append", default=[],
                    help="KEY=VALUE given to every run (e.g. flip.transfer=apic)")
    ap.add_argument("--work", default="out/validation")
    ap.add_argument("--doc", default=os.path.join(os.path.dirname(__file__), "..", "..", "docs", "validation.md"))
    ap.add_argument("--device", default="")
    ap.add_argument("--reuse", action="store_true", help="analyse the runs already in --work")
    ap.add_argument("--main-only", action="store_true", help="each case's own scene, not its variants")
    ap.add_argument("--scenes-only", action="store_true",
                    help="write each run's scene.yaml under --work and stop (runs/bench/gpu_cases.sh)")
    ap.add_argument("--resolutions", default="",
                    help="N,M: these in place of each case's resolutions (runs/bench/seeds.sh)")
    args = ap.parse_args()
    args.floe = os.path.abspath(args.floe)
    if not args.device:
        import platform
        args.device = "%s, %d cores" % (platform.processor() or platform.machine(), os.cpu_count())
    chosen = [c for c in CASES if not args.cases or c.name in args.cases.split(",")]
    failed, results = [], []
    for case in chosen:
        res = case.resolutions[:1] if args.coarse else case.resolutions
        if args.resolutions:
            res = [int(n) for n in args.resolutions.split(",")]
        runs = []
        for n in res:
            r = run_case(args, case, n)
            if r is None:  # --scenes-only
                continue
            runs.append((n, r))
            ok = r["error"] <= case.threshold or n != case.resolutions[0]
            print("%-15s %4d  value %-10.5g reference %-10.5g error %-9s %5.1f s  %s%s" % (
                case.name, n, r["value"], r["reference"], fmt_err(case, r["error"]), r["seconds"],
                r["extra"], "" if ok else "  FAILS its threshold " + fmt_err(case, case.threshold)),
                flush=True)
            if not ok:
                failed.append(case.name)
        if args.scenes_only:
            continue
        variants = []
        if hasattr(case, "variants") and not args.coarse and not args.main_only:
            for variant in case.variants():
                vr = [(n, run_case(args, case, n, variant)) for n in res]
                for n, r in vr:
                    print("%-15s %4d  %s: value %-10.5g error %s  %s" % (
                        case.name, n, "/".join(variant), r["value"], fmt_err(case, r["error"]),
                        r["extra"]))
                variants.append((variant, vr))
        results.append((case, runs, variants))
    if args.scenes_only:
        return 0
    if not args.coarse:
        write_doc(args, results)
    if failed:
        print("validation: FAILED %s" % ", ".join(failed))
        return 1
    print("validation: ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
