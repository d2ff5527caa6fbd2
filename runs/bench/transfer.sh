#!/usr/bin/env bash
# What APIC costs against FLIP: the 64^3 dam break (runs/bench/dam_break_64.yaml,
# 503k particles) with flip.transfer flip and apic, alternated ROUNDS times, one
# binary, the same backend: the median ms/step (the sum of the stages), p2g and
# g2p_advect, and the memory peak in bytes per particle. Writes
# results/transfer_<device>_<backend>.md.
#   runs/bench/transfer.sh ROUNDS BACKEND BINARY [STEPS]
set -euo pipefail
rounds=$1 backend=$2 floe=$3 steps=${4:-40}
here=$(cd "$(dirname "$0")" && pwd)
source "$here/common.sh"
out="$here/results/transfer_${tag}_${backend}.md"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
row() {  # row TRANSFER ROUND
  local log=$work/$1_$2.log
  OMP_NUM_THREADS=${OMP_NUM_THREADS:-2} "$floe" run "$here/dam_break_64.yaml" --backend "$backend" \
    --out "$work/$1" --steps "$steps" --no-frames --quiet --set flip.transfer="$1" > "$log" 2>&1
  echo "| $1 | $2 | $(awk '/step \(sum/{print $NF}' "$log") | $(awk '$1=="p2g"{print $(NF-2)}' "$log") |" \
       "$(awk '$1=="g2p_advect"{print $(NF-2)}' "$log") | $(sed -n 's/.*(\([0-9]*\) bytes per particle).*/\1/p' "$log") |"
}
{
  echo "# FLIP against APIC on the 64^3 dam break ($device, $backend)"
  echo
  echo "\`runs/bench/transfer.sh $rounds $backend BINARY $steps\`, $(basename "$floe") $("$floe" --version | sed -n 's/^commit: //p'), $steps steps from rest, alternated."
  echo
  echo "| transfer | round | ms/step | p2g ms | g2p_advect ms | bytes/particle (peak) |"
  echo "|---|---|---|---|---|---|"
  for r in $(seq "$rounds"); do row flip "$r"; row apic "$r"; done
} | tee "$out"
