#!/usr/bin/env bash
# One device call (under 10 minutes): the CUDA suite on 1 rank and on 2 ranks,
# the tiny study's test alone and under compute-sanitizer's memcheck (the crash
# of 2026-12-21), the density projection's cost (setting.sh, 0 against 0.75)
# and the sources' and open faces' (flow.sh), each while time is left.
#   bash .device/run.sh bash runs/bench/gpu_density.sh
set -u
here=$(cd "$(dirname "$0")" && pwd)
out=${OUT:-/tmp/gpu_density}
mkdir -p "$out"
nvidia-smi -L
source "$here/common.sh"
export FLOE_SOURCE_DIR=$(cd "$here/../.." && pwd)
t0=$(date +%s)
left() { echo $(( 580 - $(date +%s) + t0 )); }
summary() { grep -E "FAILED|PASSED|SKIPPED|^rc" "$1" | tail -n 15; echo "t = $(( $(date +%s) - t0 )) s"; }
FLOE_TEST_BACKEND=cuda timeout 170 floe_tests --gtest_brief=1 > "$out/cuda_1rank.log" 2>&1
echo "rc $?" >> "$out/cuda_1rank.log"; summary "$out/cuda_1rank.log"
FLOE_TEST_BACKEND=cuda OMP_NUM_THREADS=4 timeout 200 mpirun -n 2 floe_tests --gtest_brief=1 \
  > "$out/cuda_2ranks.log" 2>&1
echo "rc $?" >> "$out/cuda_2ranks.log"; summary "$out/cuda_2ranks.log"
cs=$(command -v compute-sanitizer || ls /usr/local/cuda*/bin/compute-sanitizer 2>/dev/null | head -n 1)
echo "compute-sanitizer: ${cs:-none}"
if [ -n "$cs" ] && [ "$(left)" -gt 120 ]; then
  FLOE_TEST_BACKEND=cuda timeout 100 "$cs" --tool memcheck --print-limit 20 floe_tests \
    --gtest_filter='Study.Tiny*' > "$out/tiny_memcheck.log" 2>&1
  echo "rc $?" >> "$out/tiny_memcheck.log"
  grep -E "Invalid|ERROR SUMMARY|at 0x|by 0x|Address|rc " "$out/tiny_memcheck.log" | head -n 30
fi
if [ "$(left)" -gt 100 ]; then
  timeout "$(( $(left) - 60 ))" bash "$here/setting.sh" 1 cuda "$(command -v floe)" \
    flip.density_projection "0 0.75" 40 > "$out/setting.log" 2>&1
  cat "$here"/results/setting_flip_density_projection_*_cuda.md > "$out/setting_cuda.md" 2>/dev/null
  tail -n 4 "$out/setting.log"
fi
if [ "$(left)" -gt 40 ]; then
  timeout "$(left)" bash "$here/flow.sh" cuda "$(command -v floe)" 200 > "$out/flow.log" 2>&1
  cp "$here"/results/flow_*_cuda.md "$out/" 2>/dev/null; tail -n 4 "$out/flow.log"
fi
echo "t = $(( $(date +%s) - t0 )) s"
