#!/usr/bin/env bash
# One device call (under 10 minutes) for CG's one allreduce an iteration: the
# CUDA suite on 1 rank and, suite by suite, on 2 ranks (gpu_suites.sh); then the
# step of the build before against this one, alternated (ab.sh, one rank): the
# 64^3 dam break and its column at 128^3 (4.0M particles, the compute a rank
# does in docs/scaling.md's model), with CG's iterations a step.
#   ../shared/device/pack.sh build/floe build/tests/floe_tests BEFORE/floe_base
#   bash .device/run.sh bash runs/bench/gpu_one_allreduce.sh
set -u
here=$(cd "$(dirname "$0")" && pwd)
source "$here/common.sh"
suites_first /tmp/gpu_one_allreduce
echo "== ab: $base against $new, t = $(( $(date +%s) - t0 )) s"
OMP_NUM_THREADS=4 timeout 100 bash "$here/ab.sh" 3 cuda "$base" "$new" > "$out/ab_64.log" 2>&1
echo "64^3 dam break, rc $?"; tail -n 20 "$out/ab_64.log"
cp "$here/results/ab_${tag}_cuda.md" "$out/ab_64_${tag}.md" 2> /dev/null
sed "s/cell_size: 0.015625/cell_size: 0.0078125/" "$here/dam_break_64.yaml" > "$out/column_128.yaml"
OMP_NUM_THREADS=4 timeout 150 bash "$here/ab.sh" 2 cuda "$base" "$new" -- "$out/column_128.yaml" 15 \
  > "$out/ab_128.log" 2>&1
echo "128^3 column, rc $?"; tail -n 20 "$out/ab_128.log"
cp "$here/results/ab_${tag}_cuda.md" "$out/ab_128_${tag}.md" 2> /dev/null
rm -f "$out/column_128.yaml"
echo "t = $(( $(date +%s) - t0 )) s"
