#!/usr/bin/env bash
# What letting liquid in and out costs: the river (runs/river.yaml: a kept-full
# source, an open face) and the tap (runs/tap.yaml: a rate source), STEPS steps
# each from the start on one rank: ms/step (the sum of the stages), the emit and
# drain stages' ms and share, the particles at the end. Writes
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
       "$(stage drain "$log") | $(awk -F, 'END{print $4}' "$work/$1/diagnostics.csv") |"
}
{
  echo "# Sources and open faces ($device, $backend)"
  echo
  echo "\`runs/bench/flow.sh $backend BINARY $steps\`, $(basename "$floe")" \
       "$("$floe" --version | sed -n 's/^commit: //p'), $steps steps from the start, 1 rank."
  echo
  echo "| scene | ms/step | emit | drain | particles (end) |"
  echo "|---|---|---|---|---|"
  row river
  row tap
} | tee "$out"
