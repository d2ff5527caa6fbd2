#!/usr/bin/env bash
# Faults: SIGTERM makes floe finish the step, write a checkpoint and exit 75,
# and a restart from it goes on; SIGKILL while checkpoints are being written
# leaves the newest complete one readable.
#   tests/signals.sh FLOE SCENE [launcher...]   (launcher: e.g. mpirun -n 2)
set -uo pipefail
floe=$1 scene=$2
shift 2
launch=("$@")
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
wait_for() {  # wait_for FILE-GLOB COUNT: until COUNT files match (30 s at most)
  for _ in $(seq 300); do
    [ "$(ls $1 2>/dev/null | wc -l)" -ge "$2" ] && return 0
    sleep 0.1
  done
  fail "timed out waiting for $1"
}
sets=(--set time.frames=400 --set time.fps=100 --set output.checkpoint_minutes=0 --set output.every=1000)

# SIGTERM: a clean stop with a checkpoint.
"${launch[@]}" "$floe" run "$scene" --out "$out/term" --quiet "${sets[@]}" > "$out/term.log" 2>&1 &
pid=$!
wait_for "$out/term/diagnostics.csv" 1
# Like Slurm at the time limit: every rank gets the signal (under a launcher,
# its children are the ranks).
signal_ranks() {
  if [ ${#launch[@]} -gt 0 ]; then kill -"$1" $(pgrep -P $pid); else kill -"$1" $pid; fi
}
signal_ranks TERM
wait $pid
rc=$?
cat "$out/term.log"
[ $rc -eq 75 ] || fail "exit code $rc after SIGTERM, expected 75"
ls "$out"/term/checkpoints/ckpt_*.h5 > /dev/null || fail "no checkpoint after SIGTERM"
"${launch[@]}" "$floe" run "$scene" --out "$out/term" --quiet "${sets[@]}" --restart "$out/term" \
  --steps 3 || fail "restart after SIGTERM failed"

# SIGKILL while a checkpoint is written after every frame.
"${launch[@]}" "$floe" run "$scene" --out "$out/kill" --quiet "${sets[@]}" \
  --set output.checkpoint_every=1 --set output.checkpoint_keep=3 > "$out/kill.log" 2>&1 &
pid=$!
wait_for "$out/kill/checkpoints/ckpt_*.h5" 2
signal_ranks KILL
wait $pid 2>/dev/null
ls -la "$out/kill/checkpoints"
"${launch[@]}" "$floe" run "$scene" --out "$out/kill" --quiet "${sets[@]}" \
  --set output.checkpoint_every=1 --set output.checkpoint_keep=3 --restart "$out/kill" --steps 3 ||
  fail "restart after SIGKILL failed"
echo "signals: ok"
