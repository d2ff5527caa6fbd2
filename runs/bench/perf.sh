#!/usr/bin/env bash
# Issue 6's table: ms per step of the paper's scenes at the paper's sizes and of
# the large scenes, one rank, every stage each scene calls for. Builds nothing:
# give it the floe binary. Median over the steps after a warm-up; the stage
# times are means over the whole run (the first step included).
#   runs/bench/perf.sh [path/to/floe] [backend, default auto] [rows, default all] [solver]
# rows: fig13a fig07 fig11 db256 db10m db100m db64 (db64 is the CPU target scene; db10m
# is the same dam break on 176^3 cells, 10.5M particles, for the per-particle targets).
set -euo pipefail
floe=${1:-build/floe}
backend=${2:-auto}
rows=${3:-fig13a fig07 fig11 db256 db10m db100m}
solver=${4:-mgpcg}
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
source "$here/common.sh"
mkdir -p "$here/results"
out="$here/results/perf_${tag}_${backend}_${solver}.md"
tmp=$(mktemp -d)
# name | scene | --set overrides | warm-up steps | steps | paper ms (GTX 1080) | target ms
declare -A scene=([fig13a]=runs/fig13a_rigid.yaml [fig07]=runs/fig07_oil_drop.yaml
  [fig11]=runs/fig11_boards.yaml [db256]=runs/bench/dam_break_256_bodies.yaml
  [db100m]=runs/bench/dam_break_100m.yaml [db64]=runs/bench/dam_break_64.yaml
  [db10m]=runs/bench/dam_break_64.yaml)
declare -A sets=([fig07]="air.density=1.2" [fig11]="domain.cell_size=0.0078125"
  [db10m]="domain.cell_size=0.005681818181818182")
declare -A warm=([db256]=3 [db10m]=3 [db100m]=2)
declare -A steps=([db256]=13 [db10m]=13 [db100m]=7)
declare -A paper=([fig13a]=102.51 [fig07]=152.44 [fig11]=955.18)
declare -A target=([fig13a]=3 [fig07]=6 [fig11]=12 [db256]=80 [db100m]="fits" [db64]=75
  [db10m]="200 B, 0.5 ns")
{
  echo "# Performance: whole steps at the paper's sizes and beyond ($(date -u +%Y-%m-%d))"
  echo
  echo "Device: $device; host CPU: $cpu. Backend $backend, pressure solver $solver, 1 rank."
  echo "ms/step: median after the warm-up. Particle stages: p2g + g2p_advect, ns per particle"
  echo "per step (stage means). Peak: floe's own arrays on the rank's device (or host)."
  echo
  echo "| scene | particles | cells | floe ms/step | paper ms/step (GTX 1080) | target | particle stages ns/particle | pressure iterations | peak MiB | bytes/particle | peak in |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|"
  for r in $rows; do
    w=${warm[$r]:-5}
    n=${steps[$r]:-25}
    args=()
    for s in ${sets[$r]:-}; do args+=(--set "$s"); done
    log="$tmp/$r.log"
    if ! "$floe" run "$root/${scene[$r]}" --backend "$backend" --quiet --no-frames "${args[@]}" \
      --set "pressure.solver=$solver" --steps "$n" --out "$tmp/$r" > "$log" 2>&1; then
      echo "| $r | failed: $(tail -n 1 "$log") ||||||||||"
      continue
    fi
    csv="$tmp/$r/diagnostics.csv"
    cells=$(sed -n 's/.*particles, \([0-9]* x [0-9]* x [0-9]*\) cells.*/\1/p' "$log")
    np=$(awk -F, 'NR==2{print $4}' "$csv")
    ns=$(awk -v n="$np" '$1=="p2g"||$1=="g2p_advect"{s+=$(NF-2)} END{printf "%.2f", s*1e6/n}' "$log")
    peak=$(sed -n 's/^memory: peak \([0-9.]*\) MiB.*(\([0-9]*\) bytes per particle)\(, in \)\{0,1\}\(.*\)/\1 | \2 | \4/p' "$log")
    echo "| $r | $np | $cells | $(median "$csv" 9 "$w") | ${paper[$r]:--} | ${target[$r]} | $ns | $(median "$csv" 7 "$w") | $peak |"
  done
  for r in $rows; do
    [ -f "$tmp/$r.log" ] || continue
    echo
    echo "Per-stage times, $r:"
    echo
    echo '```'
    sed -n '/^stage/,$p' "$tmp/$r.log"
    echo '```'
  done
} | tee "$out"
rm -rf "$tmp"
echo "written: $out" >&2
