#!/usr/bin/env bash
# The GPU machine's checks and measurements, in two calls of under 10 minutes
# (../shared/device/README.md: build here, pack, carry .device):
#   bash .device/run.sh bash runs/bench/gpu_session.sh suite   # CUDA suite on 1 and 2
#        ranks; a 10M-particle frame written in and beside the step loop
#   bash .device/run.sh bash runs/bench/gpu_session.sh quick   # the suite on 1 rank and
#        the frame timing alone (about 5 minutes); `frames`: the frame timing first
#   bash .device/run.sh bash runs/bench/gpu_session.sh scaling # 1, 2, 4 ranks sharing the
#        GPU (scaling.sh, weak, 128^3 columns); weak (64^3 columns) and strong (the 64^3
#        and 128^3 dam breaks) scaling of the CPU backend on 1-16 host cores
#   bash .device/run.sh bash runs/bench/gpu_session.sh mps     # the shared GPU's weak rows
#        without and with an MPS server (about 5 minutes)
#   bash .device/run.sh bash runs/bench/gpu_session.sh gather  # pressure.gather_cells 8192
#        against 32768 on 2 ranks sharing the GPU, then on 2 host cores (about 2 minutes)
#   bash .device/run.sh bash runs/bench/gpu_session.sh all     # the 1-rank suite, the shared
#        GPU's weak rows, the frame timing, the CPU scaling, the weak rows under MPS: each
#        while it fits GPU_SESSION_LIMIT seconds (590)
# Logs and tables go to $OUT (at most 8 files come back).
set -u
part=${1:-suite}
here=$(cd "$(dirname "$0")" && pwd)
out=${OUT:-/tmp/gpu_session}
mkdir -p "$out"
nvidia-smi -L
source "$here/common.sh"
echo "host cores, one loop pinned to each: $(core_speeds)"  # the CPU rows wait for the slowest
export FLOE_SOURCE_DIR=$(cd "$here/../.." && pwd) OMPI_MCA_rmaps_base_oversubscribe=1
floe=$(command -v floe)
t0=$(date +%s)
elapsed() { echo "t = $(( $(date +%s) - t0 )) s"; }
summary() { grep -E "FAILED|PASSED|SKIPPED|^rc" "$1" | tail -n 15; }

# frame_10m BACKGROUND: the 64^3 dam break's column at 172^3 cells (9.77M particles),
# a frame every step (fps 1000 keeps each step inside one frame), pressure, velocity
# and fraction fields with the particles; the summary's wait per frame against the
# step time gives the cost at one frame per 5 steps.
frame_10m() {
  timeout 90 "$floe" run "$here/dam_break_64.yaml" --out /tmp/frame_10m_$1 --steps 6 \
    --set domain.cell_size=0.005813953488372093 --set time.fps=1000 --set time.frames=20 \
    --set "output.fields=[pressure, velocity, fraction]" --set output.background=$1 \
    --quiet 2>&1 | grep -E "^floe:|^done|step \(sum|frames:" | head -n 8
  du -sh /tmp/frame_10m_$1 | tail -n 1
  rm -rf /tmp/frame_10m_$1
}

# frames: the 10M-particle frame written in the step loop, then from the background thread.
frames() {
  { echo "== in the step loop"; frame_10m false; echo "== background"; frame_10m true; } \
    2>&1 | tee "$out/frame_10m.log"
  elapsed
}

# cuda_suite SECONDS: the CUDA suite on one rank, its log and summary.
cuda_suite() {
  FLOE_TEST_BACKEND=cuda timeout "$1" floe_tests --gtest_brief=1 > "$out/cuda_1rank.log" 2>&1
  echo "rc $?" >> "$out/cuda_1rank.log"
  summary "$out/cuda_1rank.log"; elapsed
}

# weak [LOG]: 1, 2, 4 ranks sharing the GPU, one 128^3 column each (issue targets: 2
# ranks within 2.3x of one rank's step, 4 within 4.6x), logged to $out/LOG.
weak() {
  local log="$out/${1:-scaling_gpu.log}"
  timeout 150 bash "$here/scaling.sh" "$floe" cuda "1 2 4" 128 no > "$log" 2>&1
  tail -n 5 "$log"; elapsed
}

# weak_mps: the shared GPU's weak rows again with the ranks' kernels under one MPS
# server (ranks sharing a GPU otherwise take turns in time slices of the GPU); the
# server is stopped after. Its log beside the rows without it.
weak_mps() {
  command -v nvidia-cuda-mps-control > /dev/null || { echo "no nvidia-cuda-mps-control"; return; }
  export CUDA_MPS_PIPE_DIRECTORY=/tmp/floe_mps/pipe CUDA_MPS_LOG_DIRECTORY=/tmp/floe_mps/log
  mkdir -p "$CUDA_MPS_PIPE_DIRECTORY" "$CUDA_MPS_LOG_DIRECTORY"
  nvidia-cuda-mps-control -d || { echo "the MPS server did not start"; return; }
  echo "== under MPS"
  weak scaling_gpu_mps.log
  echo quit | nvidia-cuda-mps-control
  unset CUDA_MPS_PIPE_DIRECTORY CUDA_MPS_LOG_DIRECTORY
}

# gather BACKEND THREADS: the 64^3 dam break on 2 ranks (1,1,2) with the gathered level at 8192
# cells (the default) and 32768, alternated twice: ms/step (the sum of the stages),
# project_pressure, halo ms and rounds, CG iterations per step (mean).
gather() {
  for r in 1 2; do
    for g in 8192 32768; do
      OMP_NUM_THREADS=$2 timeout 60 mpirun -n 2 "$floe" run "$here/dam_break_64.yaml" --backend "$1" --out /tmp/gather_$g \
        --steps 15 --no-frames --quiet --set "domain.ranks=[1, 1, 2]" --set pressure.gather_cells=$g \
        > /tmp/gather.log 2>&1 || { echo "gather_cells $g failed: $(grep -m1 floe /tmp/gather.log)"; continue; }
      echo "round $r gather_cells $g: step $(awk '/step \(sum/{print $NF}' /tmp/gather.log)" \
        "project_pressure $(awk '$1=="project_pressure"{print $(NF-2)}' /tmp/gather.log)" \
        "halo $(awk '/of which halo/{r=$5; sub(/\(/, "", r); print $4 " ms, " r}' /tmp/gather.log) rounds;" \
        "CG $(awk -F, 'NR>1{s+=$7;n++}END{printf "%.2f", s/n}' /tmp/gather_$g/diagnostics.csv)"
    done
  done 2>&1 | tee "$out/gather_$1.log"
  elapsed
}

case $part in
suite)
  cuda_suite 150
  FLOE_TEST_BACKEND=cuda OMP_NUM_THREADS=4 timeout 420 mpirun -n 2 floe_tests --gtest_brief=1 \
    > "$out/cuda_2ranks.log" 2>&1
  echo "rc $?" >> "$out/cuda_2ranks.log"
  summary "$out/cuda_2ranks.log"; elapsed
  frames
  ;;
frames)
  frames
  cuda_suite 120
  ;;
quick)
  cuda_suite 150
  frames
  ;;
mps)
  weak
  weak_mps
  ;;
gather)
  gather cuda 4
  gather cpu 1
  ;;
scaling)
  weak
  timeout 380 bash "$here/scaling.sh" "$floe" cpu "1 2 4 8 16" 64 cpu > "$out/scaling_cpu16.log" 2>&1
  tail -n 17 "$out/scaling_cpu16.log"; elapsed
  cp "$here"/results/scaling_NVIDIA*.md "$out/" 2>/dev/null
  ;;
all)
  # One call of at most 10 minutes: each part runs only while its time limit fits.
  fits() { [ $(( $(date +%s) - t0 + $1 )) -le "${GPU_SESSION_LIMIT:-590}" ]; }
  cuda_suite 120
  if fits 150; then weak; fi
  if fits 140; then frames; fi
  if fits 120; then
    left=$(( ${GPU_SESSION_LIMIT:-590} - $(date +%s) + t0 - 5 ))
    timeout "$left" bash "$here/scaling.sh" "$floe" cpu "1 2 4 8 16" 64 cpu \
      > "$out/scaling_cpu16.log" 2>&1
    tail -n 17 "$out/scaling_cpu16.log"; elapsed
  fi
  if fits 160; then weak_mps; fi
  cp "$here"/results/scaling_NVIDIA*.md "$out/" 2>/dev/null
  ;;
*) echo "gpu_session.sh: unknown part '$part' (suite, quick, frames, mps, gather, scaling or all)" >&2; exit 2 ;;
esac
