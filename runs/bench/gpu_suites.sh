#!/usr/bin/env bash
# One device call (under 10 minutes): the CUDA suite on 1 rank; on 2 ranks one
# test suite at a time, each under its own time limit, so that a suite that hangs
# is named and the others still run (the whole 2-rank suite did not finish in
# 200 s on 2026-12-23); then the cost of sources, open faces and moving
# obstacles (flow.sh), while time is left.
#   bash .device/run.sh bash runs/bench/gpu_suites.sh
#   SUITES="Motion Contact" FLOW=0 bash .device/run.sh bash runs/bench/gpu_suites.sh
#   FLOW=0 SUITES_BUDGET=450 ... leaves the call's last 150 s to another script
set -u
here=$(cd "$(dirname "$0")" && pwd)
out=${OUT:-/tmp/gpu_suites}
mkdir -p "$out"
nvidia-smi -L
source "$here/common.sh"
export FLOE_SOURCE_DIR=$(cd "$here/../.." && pwd) FLOE_TEST_BACKEND=cuda
t0=$(date +%s)
left() { echo $(( ${SUITES_BUDGET:-580} - $(date +%s) + t0 )); }  # SUITES_BUDGET: seconds of the call it may take
summary() { grep -E "FAILED|PASSED|SKIPPED|^rc" "$1" | tail -n 15; echo "t = $(( $(date +%s) - t0 )) s"; }
timeout 170 floe_tests --gtest_brief=1 --gtest_color=no > "$out/cuda_1rank.log" 2>&1
echo "rc $?" >> "$out/cuda_1rank.log"; summary "$out/cuda_1rank.log"
# 2 ranks, suite by suite: a line per suite (rc, seconds, passed, failed); the
# last test each started is in the log (brief output would hide a hang's test).
log2=$out/cuda_2ranks.log
: > "$log2"
# SUITES="A B ..." runs those alone on 2 ranks (default: every suite).
for suite in ${SUITES:-$(floe_tests --gtest_list_tests | grep -v '^ ' | tr -d '.')}; do
  [ "$(left)" -gt 150 ] || { echo "$suite: not run (time)" | tee -a "$log2"; continue; }
  s0=$(date +%s)
  limit=45  # a suite's own limit; the stability scenes' 16 runs took past 45 s (2026-12-24)
  [ "$suite" = Scenes/Stability ] && limit=120
  OMP_NUM_THREADS=4 timeout "$limit" mpirun -n 2 floe_tests --gtest_color=no --gtest_filter="$suite.*" \
    > "$out/one.log" 2>&1
  rc=$?
  echo "$suite: rc $rc, $(( $(date +%s) - s0 )) s, $(grep -c '^\[       OK' "$out/one.log") ok," \
       "$(grep -c '^\[  FAILED  \].*ms)' "$out/one.log") failed" | tee -a "$log2"
  if [ "$rc" -ne 0 ]; then  # its whole log comes back (a few such files at most)
    cp "$out/one.log" "$out/failed_$(echo "$suite" | tr '/' '_').log"
    grep -E 'FAILED|Failure|rror|Signal|signal' "$out/one.log" | tail -n 12 | sed 's/^/    /' \
      | tee -a "$log2"
  fi
done
rm -f "$out/one.log"
echo "t = $(( $(date +%s) - t0 )) s"
if [ "${FLOW:-1}" = 1 ] && [ "$(left)" -gt 40 ]; then
  timeout "$(left)" bash "$here/flow.sh" cuda "$(command -v floe)" 200 > "$out/flow.log" 2>&1
  cp "$here"/results/flow_*_cuda.md "$out/" 2>/dev/null; tail -n 6 "$out/flow.log"
fi
echo "t = $(( $(date +%s) - t0 )) s"
