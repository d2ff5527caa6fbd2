#!/usr/bin/env bash
# One device call (a few minutes): what a halo round costs through host staging
# on one node, the number docs/scaling.md's model estimates (30 us a round). The
# 64^3 dam break on 2 ranks sharing the GPU, without and then with an MPS server
# (without it the two processes take turns on the card in time slices, so a
# round waits for the other rank's kernels; with it their kernels run side by
# side and a round costs its launches, synchronisations, copies and MPI through
# shared memory), and on 1 rank; then the Flow suite on 1 and 2 ranks. The MPS
# server is stopped after; the GPU's settings are not touched.
#   bash .device/run.sh bash runs/bench/gpu_rounds.sh
set -u
here=$(cd "$(dirname "$0")" && pwd)
out=${OUT:-/tmp/gpu_rounds}
mkdir -p "$out"
nvidia-smi -L
source "$here/common.sh"
export FLOE_SOURCE_DIR=$(cd "$here/../.." && pwd)
run() {  # name ranks [--set ...]: the step, its halo and allreduce lines, a round's mean cost
  local name=$1 n=$2
  shift 2
  OMP_NUM_THREADS=4 timeout 120 mpirun -n "$n" floe run "$here/dam_break_64.yaml" --backend cuda \
    --quiet --no-frames --steps 30 --out "$out/run_$name" "$@" > "$out/$name.log" 2>&1
  echo "== $name: rc $?"
  grep -E "^step \(|of which|halo by" "$out/$name.log"
  awk '/of which halo/ {r = $5; sub(/\(/, "", r); if (r > 0) printf "a round: %.1f us (halo ms / rounds)\n", 1000 * $4 / r}
       /of which allreduce/ {a = $4; c = $5; sub(/\(/, "", c); if (c > 0) printf "an allreduce: %.1f us\n", 1000 * a / c}' \
    "$out/$name.log"
  rm -rf "$out/run_$name"
}
run 2ranks 2 --set "domain.ranks=[1,1,2]"
if command -v nvidia-cuda-mps-control > /dev/null; then
  export CUDA_MPS_PIPE_DIRECTORY=/tmp/floe_mps/pipe CUDA_MPS_LOG_DIRECTORY=/tmp/floe_mps/log
  mkdir -p "$CUDA_MPS_PIPE_DIRECTORY" "$CUDA_MPS_LOG_DIRECTORY"
  if nvidia-cuda-mps-control -d; then
    run 2ranks_mps 2 --set "domain.ranks=[1,1,2]"
    run 1rank_mps 1
    echo quit | nvidia-cuda-mps-control
    sleep 2
  else
    echo "the MPS server did not start"
  fi
  unset CUDA_MPS_PIPE_DIRECTORY CUDA_MPS_LOG_DIRECTORY
else
  echo "no nvidia-cuda-mps-control"
fi
run 1rank 1
export FLOE_TEST_BACKEND=cuda
timeout 60 floe_tests --gtest_brief=1 --gtest_color=no --gtest_filter='Flow.*' 2>&1 | tail -n 4
OMP_NUM_THREADS=4 timeout 60 mpirun -n 2 floe_tests --gtest_brief=1 --gtest_color=no \
  --gtest_filter='Flow.*' 2>&1 | grep -E "PASSED|FAILED|SKIPPED" | tail -n 4
