#!/usr/bin/env bash
# One device call: the halo's suites on the CUDA backend on 1 and 2 ranks, then
# which rounds a run takes by itself (two ranks sharing the GPU: synchronized)
# against each forced, on the 64^3 dam break (20 steps, 2 ranks, alternated).
#   bash .device/run.sh bash runs/bench/gpu_halo_path.sh
set -u
here=$(cd "$(dirname "$0")" && pwd)
export FLOE_SOURCE_DIR=$(cd "$here/../.." && pwd) FLOE_TEST_BACKEND=cuda
nvidia-smi -L
suites='Halo.*:Transfer.*:Pressure.*:DamBreak.*:Checkpoint.*'
timeout 120 floe_tests --gtest_brief=1 --gtest_color=no --gtest_filter="$suites" 2>&1 | tail -n 3
OMP_NUM_THREADS=4 timeout 200 mpirun -n 2 floe_tests --gtest_brief=1 --gtest_color=no \
  --gtest_filter="$suites" 2>&1 | grep -E "PASSED|FAILED|SKIPPED|Failure" | head -n 8
run() {  # $1: FLOE_HALO_TRIGGERED or "auto"
  rm -rf /tmp/hp
  if [ "$1" = auto ]; then unset FLOE_HALO_TRIGGERED; else export FLOE_HALO_TRIGGERED=$1; fi
  OMP_NUM_THREADS=4 timeout 100 mpirun -n 2 floe run "$here/dam_break_64.yaml" --backend cuda \
    --quiet --no-frames --steps 20 --out /tmp/hp > /tmp/hp.log 2>&1
  echo "$1: $(grep -m1 'halo rounds' /tmp/hp.log | sed 's/floe: halo rounds //') |" \
       "$(grep -m1 'step (sum of stages)' /tmp/hp.log | awk '{print $NF}') ms/step |" \
       "halo $(grep -m1 'of which halo' /tmp/hp.log | awk '{print $4}') ms"
  unset FLOE_HALO_TRIGGERED
}
for r in 1 2; do for t in auto 0 1; do run $t; done; done
rm -rf /tmp/hp
timeout 60 floe run "$here/dam_break_64.yaml" --backend cuda --quiet --no-frames --steps 5 \
  --out /tmp/hp 2>&1 | grep -E "rank\(s\)|halo rounds" || true
