#!/usr/bin/env bash
# One device call (issue 44): what a staged halo round costs, part by part
# (round_parts.cu: the floor of a synchronize, MPI alone, floe's staged round
# through copies, the same with its kernels reading and writing the pinned
# staging, "mapped", and the mapped round signalled through pinned numbers with
# no synchronize, "triggered"), on 1 rank swapping with itself alone on the GPU
# (a cluster's one process a GPU), then on 2 ranks sharing the GPU under MPS and
# 1 rank under MPS; then the 64^3 dam break on 2 ranks under MPS with
# FLOE_HALO_TRIGGERED 0 and 1 alternated, 3 runs each; then the Halo, DamBreak,
# Flow, Multigrid, Pressure and Density suites on 2 ranks with it on.
# Writes results/round_parts_triggered_<device>.md (where $OUT is set, a copy there).
#   here:   nvcc -O3 -std=c++17 runs/bench/round_parts.cu -o build/round_parts \
#             -I/usr/lib/x86_64-linux-gnu/openmpi/include \
#             -L/usr/lib/x86_64-linux-gnu/openmpi/lib -lmpi
#           bash ../shared/device/pack.sh build/floe build/tests/floe_tests build/round_parts
#   device: bash .device/run.sh bash runs/bench/gpu_round_parts.sh   (carry .device)
set -u
here=$(cd "$(dirname "$0")" && pwd)
source "$here/common.sh"
export FLOE_SOURCE_DIR=$(cd "$here/../.." && pwd)
out="$here/results/round_parts_triggered_${tag}.md"
work=$(mktemp -d)
mps() {  # mps start|stop
  export CUDA_MPS_PIPE_DIRECTORY=/tmp/floe_mps/pipe CUDA_MPS_LOG_DIRECTORY=/tmp/floe_mps/log
  if [ "$1" = start ]; then
    mkdir -p "$CUDA_MPS_PIPE_DIRECTORY" "$CUDA_MPS_LOG_DIRECTORY"
    nvidia-cuda-mps-control -d
  else
    echo quit | nvidia-cuda-mps-control
    sleep 2
    unset CUDA_MPS_PIPE_DIRECTORY CUDA_MPS_LOG_DIRECTORY
  fi
}
{
  echo "# A staged halo round, part by part ($device)"
  echo
  echo "\`runs/bench/gpu_round_parts.sh\` ($(date -u +%F), floe $(git -C "$FLOE_SOURCE_DIR" rev-parse --short HEAD 2>/dev/null || echo '?'))."
  echo "Each way's mean over 300 rounds, the slower rank's (runs/bench/round_parts.cu says what each is)."
  echo
  echo "## 1 rank, swapping with itself, alone on the GPU (no MPS)"
  echo
  timeout 60 mpirun -n 1 round_parts
  echo
  mps start > /dev/null 2>&1 && echo "## 2 ranks sharing the GPU, MPS" || echo "## 2 ranks sharing the GPU (the MPS server did not start)"
  echo
  timeout 60 mpirun -n 2 round_parts
  echo
  echo "## 1 rank, swapping with itself, MPS"
  echo
  timeout 60 mpirun -n 1 round_parts
  echo
  echo "## The 64^3 dam break, 2 ranks [1,1,2] under MPS, 30 steps, FLOE_HALO_TRIGGERED 0 and 1"
  echo
  echo "| FLOE_HALO_TRIGGERED | run | step ms | halo ms | rounds | a round us | allreduce ms |"
  echo "|---|---|---|---|---|---|---|"
  for r in 1 2 3; do
    for t in 0 1; do halo_step "$t" "$r" 30 "$work"; done
  done
  echo
  echo "## Suites on 2 ranks with FLOE_HALO_TRIGGERED=1"
  echo
  echo '```'
  FLOE_HALO_TRIGGERED=1 FLOE_TEST_BACKEND=cuda OMP_NUM_THREADS=4 timeout 150 \
    mpirun -n 2 floe_tests --gtest_brief=1 --gtest_color=no \
    --gtest_filter='Halo.*:DamBreak.*:Flow.*:Multigrid.*:Pressure.*:Density.*' 2>&1 |
    grep -E "PASSED|FAILED|SKIPPED|Failure" | sort | uniq -c | head -n 20
  echo '```'
  mps stop > /dev/null 2>&1
} 2>&1 | tee "$out"
[ -n "${OUT:-}" ] && cp "$out" "$OUT/"
rm -rf "$work"
