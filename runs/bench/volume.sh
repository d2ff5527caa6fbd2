#!/usr/bin/env bash
# Issue 42's volume targets, one binary, each transfer: the filled volume (the
# cells the liquid fills, diagnostics.csv filled_volume) over its first value,
# its largest departure at any step and at the end, over the default scene's
# closed-box splash (4 s), the 64^3 dam break (2 s) and the floating block
# (validate.py's case over 10 s, 24 and 32 cells), with the block's rest height
# against Archimedes (its centre's mean over t > 2 s over the block's height, as
# validate.py reads it).
# Writes results/volume_<device>_<backend>.md.
#   runs/bench/volume.sh BACKEND BINARY ["flip apic"]
set -euo pipefail
backend=$1 floe=$2 transfers=${3:-"flip apic"}
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
source "$here/common.sh"
out="$here/results/volume_${tag}_${backend}.md"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
rest() {  # rest RUN: validate.py's reading of the block's rest height, its error in % of its size
  PYTHONPATH="$root/runs/validation" "$python" -c "import validate, sys
r = validate.Floating().analyse(sys.argv[1], 0)
print('%+.2f %%' % (100 * (r['value'] - r['reference']) / validate.Floating.size))" "$1"
}
block() {  # block CELLS: validate.py's floating block over 10 s (VOLUME_BLOCKS: a folder of
  # block_CELLS.yaml written beforehand, for a machine whose python lacks numpy)
  if [ -n "${VOLUME_BLOCKS:-}" ]; then echo "$VOLUME_BLOCKS/block_$1.yaml"; return; fi
  PYTHONPATH="$root/runs/validation" "$python" -c "import validate, sys
print(validate.Floating().scene(int(sys.argv[1])).replace('frames: 60', 'frames: 200'))" "$1" \
    > "$work/block_$1.yaml"
  echo "$work/block_$1.yaml"
}
runs=0
python=$(command -v /usr/bin/python3 || command -v python3)  # with numpy (Debian: python3-numpy)
row() {  # row NAME TRANSFER SCENE [--set ...]
  local name=$1 transfer=$2 scene=$3
  shift 3
  runs=$((runs + 1))
  local log=$work/run_$runs.log dir=$work/run_$runs
  OMP_NUM_THREADS=${OMP_NUM_THREADS:-2} "$floe" run "$scene" --backend "$backend" --out "$dir" \
    --no-frames --quiet --set flip.transfer="$transfer" "$@" > "$log" 2>&1
  local drift
  drift=$(awk -F, 'NR == 1 {for (i = 1; i <= NF; i++) if ($i == "filled_volume") c = i}
    NR == 2 {f0 = $c} NR > 1 {d = $c / f0 - 1; if (d < 0) d = -d; if (d > m) m = d; e = $c / f0 - 1; n++}
    END {printf "%d | %.2f %% | %+.2f %%", n, 100 * m, 100 * e}' "$dir/diagnostics.csv")
  local r="-"
  if [ -f "$dir/bodies.csv" ]; then  # VOLUME_KEEP: a folder for bodies.csv, read elsewhere
    if [ -n "${VOLUME_KEEP:-}" ]; then
      cp "$dir/bodies.csv" "$VOLUME_KEEP/bodies_$runs.csv"
      cp "$dir/diagnostics.csv" "$VOLUME_KEEP/diagnostics_$runs.csv"
    else r=$(rest "$dir"); fi
  fi
  echo "| $name | $transfer | $drift | $r |"
  rm -rf "$dir"
}
{
  echo "# The filled volume over its first value ($device, $backend)"
  echo
  echo "\`runs/bench/volume.sh $*\` ($(date -u +%Y-%m-%d), $(git -C "$root" rev-parse --short HEAD))."
  echo "Issue 42's target: within 1 % at every step; the block's rest height within 2 % of"
  echo "Archimedes."
  echo
  echo "| scene | transfer | steps | largest departure | at the end | block's rest height (t > 2 s) |"
  echo "|---|---|---|---|---|---|"
  for t in $transfers; do
    row "default scene, 4 s" "$t" "$root/runs/default.yaml" --set time.frames=100
    row "64^3 dam break, 2 s" "$t" "$here/dam_break_64.yaml"
    row "floating block 24 cells, 10 s" "$t" "$(block 24)"
    row "floating block 32 cells, 10 s" "$t" "$(block 32)"
  done
} | tee "$out"
