#!/usr/bin/env bash
# Per-stage time of the default dam break (runs/default.yaml, 2 s of simulated
# time) on each backend and on 1 and 2 ranks. Builds nothing: give it the floe
# binary. Prints one table and writes it to runs/bench/results/foundation_<device>.md.
#   runs/bench/foundation.sh [path/to/floe] [backends, default "cpu cuda"]
set -euo pipefail
floe=${1:-build/floe}
backends=${2:-cpu cuda}
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
source "$here/common.sh"
mkdir -p "$here/results"
out="$here/results/foundation_${tag}.md"
tmp=$(mktemp -d)
{
  echo "# Foundation benchmark: default dam break ($(date -u +%Y-%m-%d))"
  echo
  echo "Device: $device; host CPU: $cpu ($(nproc) cores)."
  echo "Scene: runs/default.yaml (40 x 24 x 16 cells, 36,864 particles, 2 s simulated)."
  echo "Times: ms per step, the slowest rank, summed over the whole run."
  echo
  for backend in $backends; do
    for ranks in 1 2; do
      threads=$(( $(nproc) / ranks ))
      log="$tmp/${backend}_${ranks}.log"
      OMP_NUM_THREADS=$threads mpirun -n "$ranks" "$floe" run "$root/runs/default.yaml" \
        --backend "$backend" --quiet --out "$tmp/out_${backend}_${ranks}" > "$log"
      echo "## backend $backend, $ranks rank(s), $threads OpenMP thread(s) per rank"
      echo
      echo '```'
      sed -n '/^done:/,$p' "$log"
      echo '```'
      echo
    done
  done
} | tee "$out"
rm -rf "$tmp"
echo "written: $out" >&2
