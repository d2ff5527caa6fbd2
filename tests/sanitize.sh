#!/usr/bin/env bash
# The test suite under AddressSanitizer and UndefinedBehaviorSanitizer (CPU
# backend, every finding fatal): the whole suite on 1 rank, the suites that
# exchange or move data between ranks on 2 and on 4. Too slow for CI (on a
# 2-core machine about 40 minutes for the 1-rank part); run it after a change
# to indexing, halos or buffers.
#   tests/sanitize.sh [BUILD_DIR, default build-sanitize]
# Open MPI's own allocations that it keeps until exit are not reported
# (detect_leaks=0); out-of-bounds access, use after free and undefined
# behaviour are.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build-sanitize}
mkdir -p "$build"
cmake -S "$root" -B "$build" -DFLOE_CUDA=OFF -DFLOE_SANITIZE=ON \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo > "$build/configure.log"
cmake --build "$build" -j "$(nproc)"
export ASAN_OPTIONS=detect_leaks=0 UBSAN_OPTIONS=print_stacktrace=1
export OMPI_MCA_rmaps_base_oversubscribe=1 OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
tests=$build/tests/floe_tests
ranked='Halo.*:Migration.*:RankGrid.*:Balance.*:Checkpoint.*:Probes.*:Multigrid.*:Heat.*'
ranked+=':TwoPhase.*:DamBreak.*:Bodies.*:Pressure*:Contact*:Output.*:Fields.*:Frames.*'
ranked+=':Transfer.*:Invariants.*'
echo "== 1 rank, the whole suite"
OMP_NUM_THREADS=$(nproc) "$tests" --gtest_brief=1
echo "== 2 ranks"
OMP_NUM_THREADS=1 mpirun -n 2 -x ASAN_OPTIONS -x UBSAN_OPTIONS "$tests" --gtest_brief=1 \
  --gtest_filter="$ranked"
echo "== 4 ranks, the exchanges and the decomposition"
OMP_NUM_THREADS=1 mpirun -n 4 -x ASAN_OPTIONS -x UBSAN_OPTIONS "$tests" --gtest_brief=1 \
  --gtest_filter='Halo.*:Migration.*:RankGrid.*:Multigrid.*:Balance.*'
echo "sanitize: ok"
