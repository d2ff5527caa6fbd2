#!/usr/bin/env bash
# The same cores used as threads of one rank or as ranks of one thread each
# (the issue of batched exchanges: 2 ranks x 1 thread within 1.15x of 1 rank x 2
# threads, halo <= 10 % of the step), alternating so that the machine's drift
# falls on both alike. Per round and in the median over the rounds: the step
# (sum of the stages, the slowest rank's means), the halo's ms and share, rounds
# per step, and the halo of the rank that waited least (the slowest rank's halo
# holds its waits for a slower one). The cores' speeds, probed before and after,
# head the table. Builds nothing: give it the binary.
#   runs/bench/threads_or_ranks.sh ROUNDS BACKEND BINARY [-- SCENE [STEPS] [GRID]]
# Default: the 64^3 dam break, 15 steps, the balanced split 1,1,2 of 2 ranks; a
# GRID of one number N runs N ranks on the grid floe chooses (domain.ranks open).
set -euo pipefail
[ $# -ge 3 ] || { echo "usage: $0 ROUNDS BACKEND BINARY [-- SCENE [STEPS] [GRID]]" >&2; exit 2; }
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
source "$here/common.sh"
rounds=$1 backend=$2 bin=$3
shift 3
[ $# -gt 0 ] && shift
scene=${1:-$root/runs/bench/dam_break_64.yaml}
steps=${2:-15}
grid=${3:-1,1,2}
n=$(echo "$grid" | awk -F, '{print NF == 3 ? $1 * $2 * $3 : $1}')
out="$here/results/threads_or_ranks_${tag}_${backend}.md"
tmp=$(mktemp -d)

# run LABEL RANKS LAUNCHER...: one run; appends "LABEL step halo rounds least" to the rows.
run() {
  local label=$1 ranks=$2
  shift 2
  rm -rf "$tmp/out"
  "$@" "$bin" run "$scene" --backend "$backend" --quiet --no-frames --steps "$steps" \
    ${ranks:+--set "domain.ranks=[${ranks}]"} --out "$tmp/out" > "$tmp/log" 2>&1 ||
    { echo "$label failed: $(tail -n 1 "$tmp/log")" >&2; exit 1; }
  awk -v l="$label" '/^step \(sum of stages\)/{s=$NF}
    /of which halo/{h=$4; r=$5; sub(/\(/, "", r); w=$(NF - 1)}
    END{print l, s, (h == "" ? 0 : h), (r == "" ? 0 : r), (w == "" ? 0 : w)}' "$tmp/log" >> "$tmp/rows"
  grep -o 'rank grid [0-9]* x [0-9]* x [0-9]* at the end' "$tmp/log" >> "$tmp/grids" || true
}

[ "$n" -gt 1 ] || { echo "GRID must have more than one rank" >&2; exit 2; }
fixed=$grid  # domain.ranks for the N-rank runs; none where floe chooses the grid
[[ $grid == *,* ]] || { fixed=; grid="chosen by floe"; out=${out%.md}_chosen.md; }
speeds_before=$(core_speeds)
for r in $(seq "$rounds"); do
  OMP_NUM_THREADS=$n run "1x$n" 1,1,1 env
  OMP_NUM_THREADS=1 run "${n}x1" "$fixed" mpirun -n "$n"
done
speeds_after=$(core_speeds)
{
  echo "# Threads or ranks: $(basename "$scene") on $device, backend $backend ($(date -u +%Y-%m-%d))"
  echo
  echo "$rounds rounds alternating 1 rank x $n threads and $n ranks ($grid) x 1 thread, $steps steps;"
  echo "ms/step: the sum of the stages (slowest rank's means); halo: its ms, share and rounds per step;"
  echo "least: the halo share of the rank that waited least."
  echo "One loop pinned to each core: $speeds_before before, $speeds_after after."
  echo
  echo "| round | 1 x $n step | $n x 1 step | ratio | halo ms | halo share | least | rounds |"
  echo "|---|---|---|---|---|---|---|---|"
  awk 'NR % 2 == 1 {a = $2} NR % 2 == 0 {printf "| %d | %.1f | %.1f | %.2f | %.1f | %.1f %% | %.1f %% | %d |\n",
       NR / 2, a, $2, $2 / a, $3, 100 * $3 / $2, 100 * $5 / $2, $4}' "$tmp/rows"
  med() { sort -g | awk '{a[NR]=$1} END{print (NR%2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2)}'; }
  one=$(awk 'NR % 2 == 1 {print $2}' "$tmp/rows" | med)
  many=$(awk 'NR % 2 == 0 {print $2}' "$tmp/rows" | med)
  share=$(awk 'NR % 2 == 0 {print 100 * $3 / $2}' "$tmp/rows" | med)
  least=$(awk 'NR % 2 == 0 {print 100 * $5 / $2}' "$tmp/rows" | med)
  ratio=$(awk 'NR % 2 == 0 {print $2 / a} NR % 2 == 1 {a = $2}' "$tmp/rows" | med)
  echo
  printf 'Medians: 1 x %d %.1f ms, %d x 1 %.1f ms (%.2fx of the medians; the median of the rounds'"'"' ratios %.2fx); halo %.1f %% of the step (the rank that waited least %.1f %%).\n' \
    "$n" "$one" "$n" "$many" "$(echo "$many $one" | awk '{print $1 / $2}')" "$ratio" "$share" "$least"
  if [ -s "$tmp/grids" ]; then
    echo "The $n-rank runs ended on: $(sort "$tmp/grids" | uniq -c | sed 's/^ *//' | paste -sd ';' -)."
  fi
} | tee "$out"
rm -rf "$tmp"
