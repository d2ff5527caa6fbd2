#!/usr/bin/env bash
# The cost of distribution: one scene on 1, 2, 4 and 8 ranks (one thread each,
# oversubscribed where the machine has fewer cores), two or more builds side by
# side in one run, alternating. Per build and rank grid: median ms/step, the
# halo's ms and rounds per step and the allreduces (the slowest rank's means),
# and the CG iterations per step. Builds nothing: give it the binaries.
#   runs/bench/ranks.sh BACKEND BINARY [BINARY...] [-- SCENE [STEPS] [GRIDS]]
# GRIDS: rank grids as px,py,pz separated by spaces (default: 1,1,1 1,1,2
# 2,1,1 2,2,1 2,2,2 on the 64^3 dam break, whose liquid fills the low-x side:
# 1,1,2 splits it evenly, 2,1,1 gives one rank all of it).
set -euo pipefail
[ $# -ge 2 ] || { echo "usage: $0 BACKEND BINARY [BINARY...] [-- SCENE [STEPS] [GRIDS]]" >&2; exit 2; }
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
source "$here/common.sh"
backend=$1
shift
bins=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do bins+=("$1"); shift; done
[ $# -gt 0 ] && shift
scene=${1:-$root/runs/bench/dam_break_64.yaml}
steps=${2:-20}
grids=${3:-1,1,1 1,1,2 2,1,1 2,2,1 2,2,2}
warm=5
mkdir -p "$here/results"
out="$here/results/ranks_${tag}_${backend}.md"
tmp=$(mktemp -d)
rows="$tmp/rows"
for g in $grids; do
  n=$(echo "$g" | awk -F, '{print $1 * $2 * $3}')
  for i in "${!bins[@]}"; do
    b=${bins[$i]} log="$tmp/run.log"
    rm -rf "$tmp/out"
    if ! OMP_NUM_THREADS=1 mpirun -n "$n" "$b" run "$scene" --backend "$backend" --quiet --no-frames \
      --steps "$steps" --set "domain.ranks=[$g]" --out "$tmp/out" > "$log" 2>&1; then
      echo "| $((i + 1)) | $g | failed: $(grep -m1 floe "$log") |||||" >> "$rows"
      continue
    fi
    csv="$tmp/out/diagnostics.csv"
    echo "| $((i + 1)) | $g | $(median "$csv" 9 $warm) |" \
      "$(awk '/of which halo/{print $4}' "$log") | $(awk '/of which halo/{gsub(/\(/, "", $5); print $5}' "$log") |" \
      "$(awk '/of which allreduce/{print $4}' "$log") | $(median "$csv" 7 $warm) |" >> "$rows"
  done
done
{
  echo "# Across ranks: $(basename "$scene") on $device, backend $backend ($(date -u +%Y-%m-%d))"
  echo
  echo "One thread per rank; ms/step and CG iterations: medians over steps $((warm + 1))-$steps;"
  echo "halo and allreduce: the slowest rank's mean ms per step, and halo rounds per step."
  echo
  for i in "${!bins[@]}"; do echo "- build $((i + 1)): ${bins[$i]}"; done
  echo
  echo "| build | ranks (px,py,pz) | ms/step | halo ms | halo rounds | allreduce ms | CG iterations |"
  echo "|---|---|---|---|---|---|---|"
  cat "$rows"
} | tee "$out"
rm -rf "$tmp"
echo "written: $out" >&2
