#!/usr/bin/env bash
# Runs the studies of runs/study (dam break, floating body, oil drop, spin) and puts
# their tables and plots under docs/accuracy/<study>/, with the device named.
# Builds nothing: give it the floe binary.
#   runs/study/run_all.sh [path/to/floe] [backend, default auto] [ranks, default 1]
set -euo pipefail
floe=${1:-build/floe}
backend=${2:-auto}
ranks=${3:-1}
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
source "$root/runs/bench/common.sh"
for study in dam_break floating_body oil_drop spin; do
  out=$root/docs/accuracy/$study
  mkdir -p "$out"
  start=$(date +%s)
  mpirun -n "$ranks" "$floe" study "$here/$study.yaml" --out "$out" --backend "$backend"
  echo "Device: $device, backend $backend, $ranks rank(s) (one point per rank);" \
    "$(( $(date +%s) - start )) s for the study." > "$out/device.txt"
  rm -f "$out/plot.log"
done
