#!/usr/bin/env bash
# The batch scripts of runs/slurm against a real Slurm started on this machine
# (tests/slurm/start_slurm.sh): a 2-rank CPU job, a 2-point job array, and a
# chain whose first link is stopped as at a time limit (SIGTERM to every rank)
# and requeues itself to finish from its checkpoint.
#   tests/slurm/test_slurm.sh ROOT FLOE
set -uo pipefail
if [ "$(id -u)" -ne 0 ]; then echo "slurm: skipped (slurmd needs root)"; exit 77; fi
root=$(cd "$1" && pwd) floe=$(cd "$(dirname "$2")" && pwd)/$(basename "$2")
work=$(mktemp -d)
fail() {
  echo "FAIL: $*"
  tail -n 20 "$work"/*.log "$work"/slurm/*.log 2>/dev/null
  exit 1
}
conf=$(bash "$root/tests/slurm/start_slurm.sh" "$work/slurm") || fail "slurm did not start"
export SLURM_CONF=$conf FLOE=$floe
trap 'kill $(cat "$work"/slurm/*.pid 2>/dev/null) 2>/dev/null; rm -rf "$work"' EXIT
cd "$work"
# Submits, waits (polling: sbatch --wait backs off for tens of seconds) and
# fails unless every task of the job ended with exit code 0.
run_job() {
  local id
  id=$(sbatch --parsable "$@") || return 1
  for _ in $(seq 1500); do
    [ -z "$(squeue -h -j "$id" 2>/dev/null)" ] && break
    sleep 0.2
  done
  ! scontrol show job "$id" | grep -o 'ExitCode=[0-9]*:[0-9]*' | grep -qv 'ExitCode=0:0'
}
scene=$root/runs/default.yaml
short=(--set time.frames=4 --set time.fps=50)

# A 2-rank job.
run_job --output="$work/cpu.log" "$root/runs/slurm/cpu.sbatch" "$scene" "$work/cpu" \
  "${short[@]}" || fail "the 2-rank job failed"
grep -q "2 rank(s)" "$work/cpu.log" || fail "the job did not run on 2 ranks"
[ -f "$work/cpu/frames/frame_000004.h5" ] || fail "the job wrote no last frame"

# A sweep of two points as a job array.
printf '%s\n' "--set flip.ratio=0.95 ${short[*]}" "--set flip.ratio=0.5 ${short[*]}" > points.txt
run_job --array=0-1 --output="$work/sweep_%a.log" "$root/runs/slurm/sweep.sbatch" "$scene" \
  "$work/sweep" points.txt || fail "the job array failed"
for i in 0 1; do
  [ -f "$work/sweep/point_$i/frames/frame_000004.h5" ] || fail "array point $i wrote no last frame"
done

# A chain: the first link gets SIGTERM, checkpoints, requeues; the second finishes.
long=(--set time.frames=40 --set time.fps=50 --set output.checkpoint_minutes=0)
job=$(sbatch --parsable --output="$work/chain.log" "$root/runs/slurm/chain.sbatch" "$scene" \
  "$work/chain" "${long[@]}") || fail "cannot submit the chain"
for _ in $(seq 600); do [ -f "$work/chain/diagnostics.csv" ] && break; sleep 0.1; done
scancel --signal=TERM "$job" || fail "cannot signal the chain"
# Slurm holds a requeued job back for a while; the test need not wait for that.
for _ in $(seq 600); do grep -q requeueing "$work/chain.log" 2>/dev/null && break; sleep 0.1; done
for _ in $(seq 300); do  # once requeued (pending again), let it start now
  if [ "$(squeue -h -j "$job" -o %T 2>/dev/null)" = PENDING ] &&
    scontrol update JobId="$job" StartTime=now 2>/dev/null; then break; fi
  sleep 0.2
done
for _ in $(seq 1200); do
  [ -z "$(squeue -h -j "$job" 2>/dev/null)" ] && break
  sleep 0.2
done
[ -z "$(squeue -h -j "$job" 2>/dev/null)" ] || fail "the chain did not finish"
cat "$work/chain.log"
grep -q "requeueing" "$work/chain.log" || fail "the first link did not requeue"
grep -q "link 1 ended with exit code 0" "$work/chain.log" || fail "the second link did not finish"
[ -f "$work/chain/frames/frame_000040.h5" ] || fail "the chain wrote no last frame"
# One row per step, none missing or repeated across the links.
awk -F, 'NR > 1 && $1 != NR - 1 { bad = 1 } END { exit bad }' "$work/chain/diagnostics.csv" ||
  fail "the chain's diagnostics skip or repeat steps"
echo "slurm: ok"
