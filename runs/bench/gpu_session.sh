#!/usr/bin/env bash
# One call on the GPU machine (../shared/device/README.md: build here, pack, carry
# .device): the CUDA suite on 1 rank, 1, 2 and 4 ranks sharing the GPU
# (scaling.sh, weak, 128^3 columns), the CPU backend on 1-16 host cores
# (ranks.sh: CG iterations, halo), then the CUDA suite on 2 ranks. Logs and
# tables go to $OUT (at most 8 files come back). About 7 minutes.
#   bash .device/run.sh bash runs/bench/gpu_session.sh
set -u
here=$(cd "$(dirname "$0")" && pwd)
out=${OUT:-/tmp/gpu_session}
mkdir -p "$out"
nvidia-smi -L
export FLOE_SOURCE_DIR=$(cd "$here/../.." && pwd) OMPI_MCA_rmaps_base_oversubscribe=1
floe=$(command -v floe)
t0=$(date +%s)
elapsed() { echo "t = $(( $(date +%s) - t0 )) s"; }
FLOE_TEST_BACKEND=cuda timeout 150 floe_tests --gtest_brief=1 > "$out/cuda_1rank.log" 2>&1
echo "rc $?" >> "$out/cuda_1rank.log"
grep -E "FAILED|PASSED|SKIPPED|^rc" "$out/cuda_1rank.log" | tail -n 15
elapsed
timeout 120 bash "$here/scaling.sh" "$floe" cuda "1 2 4" 128 no > "$out/scaling_gpu.log" 2>&1
tail -n 6 "$out/scaling_gpu.log"
elapsed
timeout 120 bash "$here/ranks.sh" cpu "$floe" -- "$here/dam_break_64.yaml" 16 \
  "1,1,1 2,1,1 2,2,1 2,2,2 4,2,2" > "$out/ranks_cpu16.log" 2>&1
tail -n 8 "$out/ranks_cpu16.log"
elapsed
FLOE_TEST_BACKEND=cuda OMP_NUM_THREADS=4 timeout 120 mpirun -n 2 floe_tests --gtest_brief=1 \
  > "$out/cuda_2ranks.log" 2>&1
echo "rc $?" >> "$out/cuda_2ranks.log"
grep -E "FAILED|PASSED|SKIPPED|^rc" "$out/cuda_2ranks.log" | tail -n 15
cp "$here"/results/scaling_NVIDIA*cuda.md "$here"/results/ranks_NVIDIA*cpu.md "$out/" 2>/dev/null
elapsed
