#!/usr/bin/env bash
# The test suite under AddressSanitizer and UndefinedBehaviorSanitizer (CPU
# backend, every finding fatal): ctest's own entries in a sanitizer build, the
# whole suite on 1 and 2 ranks and the exchanges and the decomposition on 4 and 8.
# A build of its own (the four entries take about 10 minutes on 2 cores);
# run it after a change to indexing, halos or buffers.
#   tests/sanitize.sh [BUILD_DIR, default build-sanitize]
# Open MPI's own allocations that it keeps until exit are not reported
# (detect_leaks=0); out-of-bounds access, use after free and undefined
# behaviour are. The ranks inherit both options from mpirun's environment.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build-sanitize}
mkdir -p "$build"
cmake -S "$root" -B "$build" -DFLOE_CUDA=OFF -DFLOE_SANITIZE=ON \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo > "$build/configure.log"
cmake --build "$build" -j "$(nproc)"
export ASAN_OPTIONS=detect_leaks=0 UBSAN_OPTIONS=print_stacktrace=1
ctest --test-dir "$build" -R '^floe_(1rank|2ranks|[48]ranks_decomposition)$' --timeout 10800 \
  --output-on-failure
echo "sanitize: ok"
