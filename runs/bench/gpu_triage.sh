#!/usr/bin/env bash
# Triage of a CUDA crash (one device call): each named test alone on 1 rank
# (rc, seconds, its last lines), and `floe run` of a scene for a few steps,
# under gdb's backtrace where the machine has gdb.
#   bash .device/run.sh bash runs/bench/gpu_triage.sh SCENE TEST...
set -u
here=$(cd "$(dirname "$0")" && pwd)
out=${OUT:-/tmp/gpu_triage}
mkdir -p "$out"
nvidia-smi -L
export FLOE_SOURCE_DIR=$(cd "$here/../.." && pwd) FLOE_TEST_BACKEND=cuda
scene=$1; shift
gdb=$(command -v gdb || true)
echo "gdb: ${gdb:-none}"
wrap() { if [ -n "$gdb" ]; then gdb -q -batch -ex run -ex bt --args "$@"; else "$@"; fi; }
for t in "$@"; do
  s0=$(date +%s)
  PETSC_OPTIONS=-no_signal_handler timeout 120 bash -c "$(declare -f wrap); gdb='$gdb'; wrap floe_tests --gtest_filter='$t'" \
    > "$out/one.log" 2>&1
  rc=$?
  echo "== $t: rc $rc, $(( $(date +%s) - s0 )) s"
  grep -vE '^\[New Thread|^\[Thread|^$' "$out/one.log" | tail -n 25 | sed 's/^/    /'
done
rm -f "$out/one.log"
echo "== floe run $scene (cuda, 3 steps)"
PETSC_OPTIONS=-no_signal_handler timeout 120 bash -c "$(declare -f wrap); gdb='$gdb'; \
  wrap floe run '$scene' --backend cuda --steps 3 --out '$out/run' --no-frames" 2>&1 \
  | grep -vE '^\[New Thread|^\[Thread' | tail -n 40
