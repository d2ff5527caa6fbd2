#!/usr/bin/env bash
# What letting liquid in and out and moving obstacles cost: the river
# (runs/river.yaml: a kept-full source, an open face, a mesh pier), the tap
# (runs/tap.yaml: a rate source into a mesh glass), the paddle tank and the pushed
# block (runs/paddle_tank.yaml, runs/pushed_block.yaml: a moving mesh), STEPS steps
# each from the start on one rank: ms/step (the sum of the stages), the emit,
# drain and move_obstacles stages' ms and share, the particles at the end. Writes
# results/flow_<device>_<backend>.md.
#   runs/bench/flow.sh BACKEND BINARY [STEPS]
set -euo pipefail
backend=$1 floe=$2 steps=${3:-200}
here=$(cd "$(dirname "$0")" && pwd)
source "$here/common.sh"
out="$here/results/flow_${tag}_${backend}.md"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
stage() { awk -v s="$1" '$1==s{print $(NF-2) " ms (" $(NF-1) " %)"}' "$2"; }
row() {  # row SCENE
  local log=$work/$1.log
  OMP_NUM_THREADS=${OMP_NUM_THREADS:-2} "$floe" run "$here/../$1.yaml" --backend "$backend" \
    --out "$work/$1" --steps "$steps" --no-frames --quiet > "$log" 2>&1
  echo "| $1 | $(awk '/step \(sum/{print $NF}' "$log") | $(stage emit "$log") |" \
       "$(stage drain "$log") | $(stage move_obstacles "$log") |" \
       "$(awk -F, 'END{print $4}' "$work/$1/diagnostics.csv") |"
}
{
  echo "# Sources, open faces and moving obstacles ($device, $backend)"
  echo
  echo "\`runs/bench/flow.sh $backend BINARY $steps\`, $(basename "$floe")" \
       "$("$floe" --version | sed -n 's/^commit: //p'), $steps steps from the start, 1 rank."
  echo
  echo "| scene | ms/step | emit | drain | move_obstacles | particles (end) |"
  echo "|---|---|---|---|---|---|"
  row river
  row tap
  row paddle_tank
  row pushed_block
} | tee "$out"
