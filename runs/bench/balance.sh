#!/usr/bin/env bash
# How evenly the particles lie over the ranks through a run: with even cuts on
# the grid of least halo (rank_grid's), with the planes following the work on
# that grid (domain.ranks fixed), and with the grid chosen for the work too (the
# default, domain.ranks open):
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
  echo "| ranks | cuts | rank grid (start / end) | worst imbalance | median imbalance | ms/step (median) | halo ms/step | CG iterations (median) |"
  echo "|---|---|---|---|---|---|---|---|"
  for n in $counts; do
    for mode in even planes follow; do
      sets=(--set "time.frames=$frames")
      [ "$mode" = even ] && sets+=(--set domain.balance.start=false --set domain.balance.above=1e6)
      [ "$mode" = planes ] && sets+=(--set "domain.ranks=[$least]")
      rm -rf "$tmp/out"
      if ! OMP_NUM_THREADS=1 mpirun -n "$n" "$floe" run "$root/runs/bench/dam_break_64.yaml" \
        --backend "$backend" --quiet --no-frames "${sets[@]}" --out "$tmp/out" > "$tmp/log" 2>&1; then
        echo "| $n | $mode | failed: $(grep -m1 floe "$tmp/log") ||||||"
        continue
      fi
      grid=$(grep -o "rank(s) as [0-9 x]*" "$tmp/log" | sed 's/rank(s) as //; s/ *$//')
      [ "$mode" = even ] && least=$(echo "$grid" | sed 's/ x /, /g')
      end=$(grep -o "rank grid [0-9 x]* at the end" "$tmp/log" | sed 's/rank grid //; s/ at the end//')
      csv="$tmp/out/diagnostics.csv"
      worst=$(awk -F, 'NR>1 && $14>m{m=$14} END{print m}' "$csv")
      halo=$(grep -m1 "of which halo" "$tmp/log" | awk '{print $4}')
      echo "| $n | $mode | $grid / $end | $worst | $(median "$csv" 14 0) | $(median "$csv" 9 2) | $halo | $(median "$csv" 7 0) |"
    done
  done
} | tee "$out"
rm -rf "$tmp"
echo "written: $out" >&2
