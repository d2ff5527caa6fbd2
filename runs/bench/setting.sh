#!/usr/bin/env bash
# What one scene setting costs: the 64^3 dam break (runs/bench/dam_break_64.yaml,
# 503k particles) with KEY at each of VALUES, alternated ROUNDS times, one binary,
# the same backend: the median ms/step (the sum of the stages), the stages a
# setting moves (p2g, project_pressure, project_density, g2p_advect), the memory
# peak in bytes per particle, and the filled volume at the end over the
# particles' volume. Writes results/setting_<key>_<device>_<backend>.md.
#   runs/bench/setting.sh ROUNDS BACKEND BINARY KEY "VALUE VALUE..." [STEPS]
# e.g. runs/bench/setting.sh 2 cpu build-cpu/floe flip.density_projection "0 1"
set -euo pipefail
rounds=$1 backend=$2 floe=$3 key=$4 values=$5 steps=${6:-40}
here=$(cd "$(dirname "$0")" && pwd)
source "$here/common.sh"
out="$here/results/setting_$(echo "$key" | tr . _)_${tag}_${backend}.md"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
stage() { awk -v s="$1" '$1==s{print $(NF-2)}' "$2"; }
row() {  # row VALUE ROUND
  local log=$work/$1_$2.log
  OMP_NUM_THREADS=${OMP_NUM_THREADS:-2} "$floe" run "$here/dam_break_64.yaml" --backend "$backend" \
    --out "$work/$1" --steps "$steps" --no-frames --quiet --set "$key=$1" > "$log" 2>&1
  local filled
  filled=$(awk -F, 'NR>1{f=$15; l=$5} END{printf "%.4f", f / l}' "$work/$1/diagnostics.csv")
  echo "| $1 | $2 | $(awk '/step \(sum/{print $NF}' "$log") | $(stage p2g "$log") |" \
       "$(stage project_pressure "$log") | $(stage project_density "$log") |" \
       "$(stage g2p_advect "$log") |" \
       "$(sed -n 's/.*(\([0-9]*\) bytes per particle).*/\1/p' "$log") | $filled |"
}
{
  echo "# $key on the 64^3 dam break ($device, $backend)"
  echo
  echo "\`runs/bench/setting.sh $rounds $backend BINARY $key \"$values\" $steps\`," \
       "$(basename "$floe") $("$floe" --version | sed -n 's/^commit: //p'), $steps steps from rest, alternated."
  echo
  echo "| $key | round | ms/step | p2g ms | project_pressure ms | project_density ms |" \
       "g2p_advect ms | bytes/particle (peak) | filled / particles' volume (end) |"
  echo "|---|---|---|---|---|---|---|---|---|"
  for r in $(seq "$rounds"); do
    for v in $values; do row "$v" "$r"; done
  done
} | tee "$out"
