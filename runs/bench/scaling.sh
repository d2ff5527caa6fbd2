#!/usr/bin/env bash
# Scaling across ranks (one GPU per rank on a multi-GPU node; on one GPU or on
# CPUs it checks the script and the communication): weak scaling, one dam-break
# column of N^3 cells per rank side by side along x (the same particles per
# rank), and strong scaling: of runs/bench/dam_break_256_bodies.yaml (20.9M
# particles; strong = yes), or of the 64^3 and 128^3 dam breaks (503k and 4.0M
# particles; strong = cpu, sized for CPU cores). Per-stage times, halo and
# allreduce time, pressure iterations. Builds nothing: give it the floe binary.
#   runs/bench/scaling.sh [floe] [backend] ["1 2 4 8"] [N, default 128] [strong: yes|cpu|no]
set -euo pipefail
floe=${1:-build/floe}
backend=${2:-auto}
counts=${3:-1 2 4 8}
n=${4:-128}
strong=${5:-yes}
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
source "$here/common.sh"
mkdir -p "$here/results"
out="$here/results/scaling_${tag}_${backend}.md"
tmp=$(mktemp -d)
steps=12
warm=4
threads=$(( $(nproc) / $(echo "$counts" | awk '{print $NF}') ))
[ "$threads" -ge 1 ] || threads=1

# weak_scene RANKS: RANKS columns of n^3 cells, rank r owns column r.
weak_scene() {
  local r=$1 f="$tmp/weak_$1.yaml"
  {
    echo "domain: {size: [$r, 1.0, 1.0], cell_size: $(awk -v n="$n" 'BEGIN{printf "%.17g", 1/n}'), ranks: [$r, 1, 1]}"
    echo "materials: {water: {density: 1000}}"
    echo "fluids:"
    for ((i = 0; i < r; ++i)); do
      echo "  - {shape: box, material: water, min: [$i, 0, 0], max: [$i.4, 0.6, 1.0]}"
    done
    echo "time: {frames: 50, fps: 25, cfl: 1.0}"
    echo "flip: {ratio: 0.95, particles_per_cell: 8, seed: 1}"
  } > "$f"
  echo "$f"
}

# row NAME RANKS SCENE [--set KEY=VALUE...]: one run, one table row.
row() {
  local name=$1 r=$2 scene=$3 log="$tmp/$1_$2.log"
  shift 3
  if ! OMP_NUM_THREADS=$threads mpirun -n "$r" "$floe" run "$scene" --backend "$backend" \
    --quiet --no-frames --steps $steps --out "$tmp/${name}_$r" "$@" > "$log" 2>&1; then
    echo "| $name | $r | failed: $(grep -m1 'floe' "$log") |||||||||"
    return
  fi
  local csv="$tmp/${name}_$r/diagnostics.csv"
  # Stage lines: name, paper reference, mean rank ms, slowest rank ms, share, "%".
  stage() { awk -v s="$1" '$1==s{print $(NF-3) " / " $(NF-2)}' "$log"; }
  local part=$(awk '$1=="p2g"||$1=="g2p_advect"{m+=$(NF-3); s+=$(NF-2)} END{printf "%.2f / %.2f", m, s}' "$log")
  echo "| $name | $r | $(awk -F, 'NR==2{print $4}' "$csv") | $(median "$csv" 9 $warm) | $part |" \
    "$(stage project_pressure) | $(awk '/of which halo/{print $4}' "$log") |" \
    "$(awk '/of which halo/{r=$5; sub(/\(/, "", r); print r}' "$log") |" \
    "$(awk '/of which allreduce/{print $4}' "$log") | $(median "$csv" 7 $warm) | $(median "$csv" 14 $warm) |"
}

{
  echo "# Scaling across ranks ($(date -u +%Y-%m-%d))"
  echo
  echo "Device: $device; host CPU: $cpu. Backend $backend, $threads OpenMP thread(s) per rank."
  echo "ms/step: median over steps $((warm + 1))-$steps; stage, halo and allreduce times: means"
  echo "over the run, the slowest rank. Weak: one $n^3-cell dam-break column per rank."
  echo
  echo "Stage columns: the mean rank's ms / the slowest rank's; imbalance: particles max/mean."
  echo
  echo "| run | ranks | particles | ms/step | p2g+g2p_advect ms | pressure ms | halo ms | halo rounds | allreduce ms | CG iterations | imbalance |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|"
  for r in $counts; do row weak "$r" "$(weak_scene "$r")"; done
  if [ "$strong" = yes ]; then
    for r in $counts; do row strong "$r" "$root/runs/bench/dam_break_256_bodies.yaml"; done
  elif [ "$strong" = cpu ]; then
    for r in $counts; do row strong_64 "$r" "$root/runs/bench/dam_break_64.yaml"; done
    for r in $counts; do
      row strong_128 "$r" "$root/runs/bench/dam_break_64.yaml" --set domain.cell_size=0.0078125
    done
  fi
} | tee "$out"
rm -rf "$tmp"
echo "written: $out" >&2
