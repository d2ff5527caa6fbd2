#!/usr/bin/env bash
# One device call (issue 44): the 64^3 dam break on 2 ranks sharing the GPU
# under MPS, 100 steps, FLOE_HALO_TRIGGERED 0 and 1 alternated 4 times: step,
# halo and allreduce time (the slower rank's). Writes $OUT/triggered.md.
#   device: bash .device/run.sh bash runs/bench/gpu_triggered.sh   (carry .device)
set -u
here=$(cd "$(dirname "$0")" && pwd)
out=${OUT:-/tmp/gpu_triggered}
mkdir -p "$out"
source "$here/common.sh"
export FLOE_SOURCE_DIR=$(cd "$here/../.." && pwd)
export CUDA_MPS_PIPE_DIRECTORY=/tmp/floe_mps/pipe CUDA_MPS_LOG_DIRECTORY=/tmp/floe_mps/log
mkdir -p "$CUDA_MPS_PIPE_DIRECTORY" "$CUDA_MPS_LOG_DIRECTORY"
nvidia-cuda-mps-control -d
work=$(mktemp -d)
{
  nvidia-smi -L
  echo "| FLOE_HALO_TRIGGERED | run | step ms | halo ms | rounds | a round us | allreduce ms |"
  echo "|---|---|---|---|---|---|---|"
  for r in 1 2 3 4; do
    for t in 0 1; do
      halo_step "$t" "$r" 100 "$work"
    done
  done
} 2>&1 | tee "$out/triggered.md"
echo quit | nvidia-cuda-mps-control
rm -rf "$work"
