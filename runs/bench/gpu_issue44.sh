#!/usr/bin/env bash
# One device call (under 10 minutes) for issue 44's changes (narrowed rounds,
# box-by-box smoothing): the CUDA suite on 1 rank and, suite by suite, the
# suites they touch on 2 ranks (gpu_suites.sh); then what docs/scaling.md's
# model needs of a GPU: a step of the 64^3 dam break's column at 128^3 (4.0M
# particles, one rank: the compute a rank does in the model's weak scaling), and
# the 64^3 dam break on 2 ranks sharing the GPU (a round's cost through host
# staging on one node: launch, synchronize, copies, MPI, no network).
#   bash .device/run.sh bash runs/bench/gpu_issue44.sh
set -u
here=$(cd "$(dirname "$0")" && pwd)
out=${OUT:-/tmp/gpu_issue44}
mkdir -p "$out"
export OUT=$out
SUITES=${SUITES:-"Halo Multigrid Pressure Density DamBreak TwoPhase Flow Pressure/PressureSolvers
  Systems/MultigridAgainstPetsc Checkpoint"} FLOW=0 bash "$here/gpu_suites.sh"
source "$here/common.sh"
export FLOE_SOURCE_DIR=$(cd "$here/../.." && pwd)
run() {  # name ranks steps [--set ...]: the run's stage table and halo lines
  local name=$1 n=$2 steps=$3
  shift 3
  OMP_NUM_THREADS=4 timeout 150 mpirun -n "$n" floe run "$here/dam_break_64.yaml" --backend cuda \
    --quiet --no-frames --steps "$steps" --out "$out/run_$name" "$@" > "$out/$name.log" 2>&1
  echo "== $name: rc $?"
  grep -E "^stage|^p2g|^build_level|^project|^extrap|^g2p|^step \(|of which|halo by|balance|particles" \
    "$out/$name.log" | head -n 24
  awk -F, 'NR > 1 {it += $7; d += $16; n++} END {if (n) print "CG iterations a step", it / n, "density", d / n}' \
    "$out/run_$name/diagnostics.csv" 2> /dev/null
  rm -rf "$out/run_$name"
}
run column_128 1 15 --set domain.cell_size=0.0078125
run dam_break_64_2ranks 2 30 --set "domain.ranks=[1,1,2]"
run dam_break_64_1rank 1 30
