#!/usr/bin/env bash
# Faults a new user meets at the command line, each with what floe must do:
# - a single-dash (PETSc) option without mpirun runs (argv ends in a null pointer);
# - a restart of a run that already finished says so and exits 0;
# - a second run on a folder in use is refused (exit 2, naming the first run's host
#   and pid) and leaves the first run's output whole;
# - a bad number on the command line names the option and the text;
# - a grid past the index or past the machine's memory is refused before any rank
#   allocates, with the figures;
# - a disk that fills: the failed write names its file and the space, the frames
#   before it stay; a fixed time.dt above the CFL limit is said once;
# - --check says that it ran.
#   tests/faults.sh FLOE SOURCE_DIR
set -uo pipefail
floe=$1 root=$2
out=$(mktemp -d)
trap 'kill $first 2>/dev/null; umount "$out/full" 2>/dev/null; rm -rf "$out"' EXIT
first=
fail() { echo "FAIL: $*"; exit 1; }
scene=$root/runs/stability/cfl5.yaml

"$floe" run "$scene" --out "$out/petsc" --steps 2 --quiet -pressure_ksp_monitor > "$out/petsc.log" 2>&1
rc=$?
[ $rc -eq 0 ] || { cat "$out/petsc.log"; fail "a PETSc option without mpirun: exit $rc"; }

"$floe" run "$scene" --out "$out/done" --quiet --set output.checkpoint_every=4 > /dev/null 2>&1 ||
  fail "the run to its end failed"
"$floe" run "$scene" --out "$out/done" --quiet --set output.checkpoint_every=4 \
  --restart "$out/done" > "$out/again.log" 2>&1
rc=$?
cat "$out/again.log"
[ $rc -eq 0 ] || fail "restarting a finished run: exit $rc"
grep -q "already reached its last frame" "$out/again.log" || fail "no word that the run had finished"

# Two runs on one folder: the second is refused while the first writes.
"$floe" run "$scene" --out "$out/shared" --quiet --set time.frames=100000 > "$out/first.log" 2>&1 &
first=$!
for _ in $(seq 300); do [ -f "$out/shared/floe.lock" ] && break; sleep 0.1; done
[ -f "$out/shared/floe.lock" ] || fail "the first run made no lock"
"$floe" run "$scene" --out "$out/shared" --quiet > "$out/second.log" 2>&1
rc=$?
cat "$out/second.log"
[ $rc -eq 2 ] || fail "the second run on a folder in use: exit $rc, expected 2"
grep -q "in use by the run of pid $first on host $(hostname)" "$out/second.log" ||
  fail "the refusal does not name the first run's pid and host"
kill -KILL $first; wait $first 2>/dev/null
[ -s "$out/shared/diagnostics.csv" ] || fail "the first run's log is gone"
# Its lock stays behind a SIGKILL; the next run takes it over.
"$floe" run "$scene" --out "$out/shared" --quiet --steps 2 > "$out/third.log" 2>&1 ||
  { cat "$out/third.log"; fail "the run after a killed one did not take over its lock"; }
grep -q "taking over" "$out/third.log" || fail "no word of the stale lock taken over"
[ ! -e "$out/shared/floe.lock" ] || fail "the lock outlived its run"

"$floe" run "$scene" --out "$out/steps" --steps abc > "$out/steps.log" 2>&1
rc=$?
[ $rc -eq 2 ] && grep -q -- "--steps takes a whole number, not 'abc'" "$out/steps.log" ||
  { cat "$out/steps.log"; fail "--steps abc: exit $rc"; }

# Sizes refused before any rank allocates, with the figure: past the index, past memory.
"$floe" run "$root/runs/default.yaml" --dry-run --set domain.cell_size=0.00001 > "$out/big.log" 2>&1
rc=$?
[ $rc -eq 2 ] && grep -q "domain: a rank's box of .* cells (ghost layers included) is over 2^32" "$out/big.log" ||
  { cat "$out/big.log"; fail "a grid past the index: exit $rc"; }
"$floe" run "$root/runs/default.yaml" --dry-run --set domain.cell_size=0.000625 > "$out/mem.log" 2>&1
rc=$?
[ $rc -eq 2 ] && grep -q "domain: the busiest rank needs about .* GiB .* but has .* GiB of host memory" "$out/mem.log" ||
  { cat "$out/mem.log"; fail "a grid past memory: exit $rc"; }

# A disk that fills: the write that fails says so and names its file; what was
# written before stays whole. (Needs a tmpfs mount: root, as CI runs.)
mkdir -p "$out/full"
if mount -t tmpfs -o size=400k tmpfs "$out/full" 2> /dev/null; then
  "$floe" run "$scene" --out "$out/full/run" --quiet > "$out/full.log" 2>&1
  rc=$?
  cp "$out/full/run/frames/frame_000000.h5" "$out/frame0.h5" 2> /dev/null
  umount "$out/full"
  [ $rc -ne 0 ] && grep -q "writing frame .*full/run/frames/frame_.*no space left on device" "$out/full.log" ||
    { grep floe "$out/full.log"; fail "a full disk: exit $rc, or no word of the space"; }
  [ -s "$out/frame0.h5" ] || fail "the first frame was lost when the disk filled"
else
  echo "faults: no tmpfs mount here (not root): the full-disk case skipped"
fi

# A fixed time.dt above the CFL limit is said, once.
"$floe" run "$root/runs/stability/fixed_dt_too_large.yaml" --out "$out/dt" --steps 4 > "$out/dt.log" 2>&1 ||
  fail "the fixed-dt run failed"
[ "$(grep -c "is above the CFL limit" "$out/dt.log")" -eq 1 ] || { cat "$out/dt.log"; fail "the dt split not said once"; }

"$floe" run "$scene" --out "$out/check" --steps 3 --check > "$out/check.log" 2>&1 ||
  fail "--check run failed"
grep -q "check: every invariant held" "$out/check.log" || { cat "$out/check.log"; fail "--check said nothing"; }
echo "faults: ok"
