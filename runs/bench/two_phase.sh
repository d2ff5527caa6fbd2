#!/usr/bin/env bash
# What the air phase costs: Fig. 7 (an oil drop into water, runs/fig07_oil_drop.yaml,
# 64^3) with the free surface and with MultiFLIP air, ms per step on one rank.
# Builds nothing: give it the floe binary. Median over steps after a warm-up.
#   runs/bench/two_phase.sh [path/to/floe] [steps, default 40] [backend, default auto]
set -euo pipefail
floe=${1:-build/floe}
steps=${2:-40}
backend=${3:-auto}
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
source "$here/common.sh"
mkdir -p "$here/results"
out="$here/results/two_phase_${tag}_${backend}.md"
tmp=$(mktemp -d)
warm=10
{
  echo "# The cost of the air phase: Fig. 7 at 64^3 ($(date -u +%Y-%m-%d))"
  echo
  echo "Device: $device; host CPU: $cpu. Backend $backend, 1 rank."
  echo "Median over steps $((warm + 1))-$steps. Paper (GTX 1080, with air): 152.44 ms/step, 470k particles."
  echo
  echo "| case | particles | ms/step | pressure iterations (median) |"
  echo "|---|---|---|---|"
  for c in free_surface air; do
    set_air=()
    [ "$c" = air ] && set_air=(--set air.density=1.2)
    "$floe" run "$root/runs/fig07_oil_drop.yaml" --backend "$backend" --quiet "${set_air[@]}" \
      --steps "$steps" --out "$tmp/$c" > "$tmp/$c.log"
    csv="$tmp/$c/diagnostics.csv"
    echo "| $c | $(awk -F, 'NR==2{print $4}' "$csv") | $(median "$csv" 9 $warm) | $(median "$csv" 7 $warm) |"
  done
  for c in free_surface air; do
    echo
    echo "Per-stage times, $c:"
    echo
    echo '```'
    sed -n '/^stage/,$p' "$tmp/$c.log"
    echo '```'
  done
} | tee "$out"
rm -rf "$tmp"
echo "written: $out" >&2
