#!/usr/bin/env bash
# What a step sends: per build and rank grid, the halo rounds and the bytes and
# messages of the busiest rank per step (the run summary's counts: the same on
# any machine), and the allreduces, on the 64^3 dam break. Builds nothing.
#   runs/bench/halo_bytes.sh BINARY [BINARY...] [-- SCENE [STEPS] [GRIDS]]
# GRIDS: px,py,pz separated by spaces (default 1,1,2 2,2,2 4,2,2, docs/scaling.md's).
# SUFFIX=name: the table goes to results/halo_bytes_TAG_name.md (keeps earlier tables).
set -euo pipefail
[ $# -ge 1 ] || { echo "usage: $0 BINARY [BINARY...] [-- SCENE [STEPS] [GRIDS]]" >&2; exit 2; }
here=$(cd "$(dirname "$0")" && pwd)
source "$here/common.sh"
bins=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do bins+=("$1"); shift; done
[ $# -gt 0 ] && shift
scene=${1:-$here/dam_break_64.yaml}
steps=${2:-5}
grids=${3:-1,1,2 2,2,2 4,2,2}
mkdir -p "$here/results"
out="$here/results/halo_bytes_${tag}${SUFFIX:+_$SUFFIX}.md"
tmp=$(mktemp -d)
{
  echo "# What a step sends: $(basename "$scene"), $steps steps, CPU backend ($(date -u +%Y-%m-%d))"
  echo
  echo "The run summary's means per step; the counts do not depend on the machine."
  echo
  for i in "${!bins[@]}"; do echo "- build $((i + 1)): ${bins[$i]}"; done
  echo
  echo "| build | ranks (px,py,pz) | halo rounds | MB (busiest rank) | messages | allreduces |"
  echo "|---|---|---|---|---|---|"
  for g in $grids; do
    n=$(echo "$g" | awk -F, '{print $1 * $2 * $3}')
    for i in "${!bins[@]}"; do
      log="$tmp/run.log"
      rm -rf "$tmp/out"
      OMP_NUM_THREADS=1 mpirun -n "$n" "${bins[$i]}" run "$scene" --backend cpu --quiet --no-frames \
        --steps "$steps" --set "domain.ranks=[$g]" --out "$tmp/out" > "$log" 2>&1 || {
        echo "| $((i + 1)) | $g | failed: $(grep -m1 floe "$log") |||"; continue; }
      halo=$(grep -m1 'of which halo' "$log")
      rounds=$(echo "$halo" | sed -E 's/.*\(([0-9]+) rounds.*/\1/')
      mb=$(echo "$halo" | sed -E 's/.*sent ([0-9.]+) MB in ([0-9]+) messages.*/\1/')
      msgs=$(echo "$halo" | sed -E 's/.*sent ([0-9.]+) MB in ([0-9]+) messages.*/\2/')
      allr=$(grep -m1 'of which allreduce' "$log" | sed -E 's/.*\(([0-9]+) per step.*/\1/')
      echo "| $((i + 1)) | $g | $rounds | $mb | $msgs | $allr |"
    done
  done
} | tee "$out"
rm -rf "$tmp"
echo "written: $out" >&2
