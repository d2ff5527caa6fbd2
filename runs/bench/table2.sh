#!/usr/bin/env bash
# Table 2 of the paper: ms per step of the three rigid-body constraints on the
# same scene (runs/fig10_rigid_models.yaml, 64^3, about 460k particles).
# Builds nothing: give it the floe binary. Median over steps after a warm-up.
#   runs/bench/table2.sh [path/to/floe] [steps, default 60] [backend, default auto]
set -euo pipefail
floe=${1:-build/floe}
steps=${2:-60}
backend=${3:-auto}
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
source "$here/common.sh"
mkdir -p "$here/results"
out="$here/results/table2_${tag}.md"
tmp=$(mktemp -d)
warm=10
declare -A paper=([shape_matching]=102.51 [macklin]=104.47 [rigid_fluid]=87.67)
{
  echo "# Table 2: the three rigid constraints on Fig. 10 ($(date -u +%Y-%m-%d))"
  echo
  echo "Device: $device, backend $backend, 1 rank. Median ms/step over steps $((warm + 1))-$steps."
  echo "Paper: GTX 1080, its own CUDA code."
  echo
  echo "| constraint | particles | floe ms/step | paper ms/step | pressure iterations (median) |"
  echo "|---|---|---|---|---|"
  for c in shape_matching macklin rigid_fluid; do
    log="$tmp/$c.log"
    "$floe" run "$root/runs/fig10_rigid_models.yaml" --backend "$backend" --quiet \
      --set "materials.wood.constraint=$c" --steps "$steps" --out "$tmp/$c" > "$log"
    n=$(awk -F, 'NR==2{print $4}' "$tmp/$c/diagnostics.csv")
    med() { median "$tmp/$c/diagnostics.csv" "$1" $warm; }
    echo "| $c | $n | $(med 9) | ${paper[$c]} | $(med 7) |"
  done
  echo
  echo "Per-stage times of the last constraint's run:"
  echo
  echo '```'
  sed -n '/^stage/,$p' "$tmp/rigid_fluid.log"
  echo '```'
} | tee "$out"
rm -rf "$tmp"
echo "written: $out" >&2
