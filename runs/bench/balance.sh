#!/usr/bin/env bash
# How evenly the particles lie over the ranks through a run, with the cut
# planes following the work (domain.balance, the default) and with even cuts:
# the 64^3 dam break on 8 and 16 ranks (one thread each, oversubscribed where
# the machine has fewer cores). Per run: the particle imbalance (busiest rank /
# mean) at its worst and median over the steps, ms/step, CG iterations.
#   runs/bench/balance.sh [floe] [backend] ["8 16"] [frames]
set -euo pipefail
floe=${1:-build/floe}
backend=${2:-cpu}
counts=${3:-8 16}
frames=${4:-4}
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
source "$here/common.sh"
mkdir -p "$here/results"
out="$here/results/balance_${tag}_${backend}.md"
tmp=$(mktemp -d)
{
  echo "# Particles per rank through a run: 64^3 dam break, $device, backend $backend ($(date -u +%Y-%m-%d))"
  echo
  echo "$frames frames; imbalance = the busiest rank's particles / the mean, per step (diagnostics.csv)."
  echo
  echo "| ranks | cuts | worst imbalance | median imbalance | ms/step (median) | CG iterations (median) |"
  echo "|---|---|---|---|---|---|"
  for n in $counts; do
    for mode in follow even; do
      sets=(--set "time.frames=$frames")
      [ "$mode" = even ] && sets+=(--set domain.balance.start=false --set domain.balance.above=1e6)
      rm -rf "$tmp/out"
      if ! OMP_NUM_THREADS=1 mpirun -n "$n" "$floe" run "$root/runs/bench/dam_break_64.yaml" \
        --backend "$backend" --quiet --no-frames "${sets[@]}" --out "$tmp/out" > "$tmp/log" 2>&1; then
        echo "| $n | $mode | failed: $(grep -m1 floe "$tmp/log") ||||"
        continue
      fi
      csv="$tmp/out/diagnostics.csv"
      worst=$(awk -F, 'NR>1 && $14>m{m=$14} END{print m}' "$csv")
      echo "| $n | $mode | $worst | $(median "$csv" 14 0) | $(median "$csv" 9 2) | $(median "$csv" 7 0) |"
    done
  done
} | tee "$out"
rm -rf "$tmp"
echo "written: $out" >&2
