#!/usr/bin/env bash
# One device call: flip.predict_pressure on the GPU with its push grown past the
# surface (extrapolate_faces' layer kernel and round): the suites that run it
# (Pressure: the turning columns and the hydrostatic column with it on;
# Checkpoint: the restart bit for bit with it on) on 1 and 2 ranks, then its cost
# on the 64^3 dam break (setting.sh, 100 steps, three alternated rounds).
#   bash .device/run.sh bash runs/bench/gpu_predict.sh
set -u
here=$(cd "$(dirname "$0")" && pwd)
out=${OUT:-/tmp/gpu_predict}
mkdir -p "$out"
nvidia-smi -L | tee "$out/predict.md"
export FLOE_SOURCE_DIR=$(cd "$here/../.." && pwd) FLOE_TEST_BACKEND=cuda
filter='Pressure.*:Checkpoint*'
timeout 120 floe_tests --gtest_color=no --gtest_filter="$filter" > "$out/predict_1rank.log" 2>&1
echo "1 rank: rc $?" | tee -a "$out/predict.md"
timeout 180 mpirun -n 2 floe_tests --gtest_color=no --gtest_filter="$filter" > "$out/predict_2ranks.log" 2>&1
echo "2 ranks: rc $?" | tee -a "$out/predict.md"
grep -hE "turning|OK|FAILED" "$out/predict_1rank.log" "$out/predict_2ranks.log" | sort | uniq -c \
  | tee -a "$out/predict.md"
timeout 200 bash "$here/setting.sh" 3 cuda "$(command -v floe)" flip.predict_pressure "false true" 100 \
  2>&1 | tee -a "$out/predict.md"
cp "$here"/results/setting_flip_predict_pressure_*cuda.md "$out/" 2>/dev/null
