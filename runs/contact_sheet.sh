#!/usr/bin/env bash
# The paper's figure scenes at a quick size, each run a few frames, meshed
# (smoothed surfaces, floe mesh's default), rendered from the camera that frames
# them and tiled into docs/contact_sheet.png. Builds nothing: give it the floe binary.
#   runs/contact_sheet.sh [path/to/floe]
set -euo pipefail
floe=${1:-build/floe}
root=$(cd "$(dirname "$0")/.." && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
items=()
shoot() {  # shoot NAME TITLE FRAMES [--set ...]
  local name=$1 title=$2 frames=$3
  shift 3
  # Only the first and the shown frame are written (and meshed).
  "$floe" run "$root/runs/$name.yaml" --quiet --out "$tmp/$name" --set time.frames="$frames" \
    --set output.every="$frames" "$@" > /dev/null
  "$floe" mesh "$tmp/$name" > /dev/null
  "$floe" render "$tmp/$name" --surface --size 640x400 > /dev/null
  items+=("$title (frame $frames)=$tmp/$name/render/surface_$(printf %06d "$frames").png")
}
shoot fig01_soft_bodies "Fig. 1 soft bodies" 20
shoot fig06_melting "Fig. 6 melting" 20
shoot fig07_oil_drop "Fig. 7 oil drop" 20 --set domain.cell_size=0.03125
shoot fig08_bunny_pour "Fig. 8 bunny pour" 20
shoot fig09_pipe "Fig. 9 pipe" 20
shoot fig11_boards "Fig. 11 boards" 20
shoot fig12_oil_bunny "Fig. 12 oil bunny" 20 --set domain.cell_size=0.03125
shoot fig13a_rigid "Fig. 13a rigid" 20 --set domain.cell_size=0.03125
shoot fig13c_immiscible "Fig. 13c immiscible" 20 --set domain.cell_size=0.03125
shoot tap "Tap into a glass" 40
shoot river "River past a pier" 60
shoot paddle_tank "Paddle wave tank" 60
shoot pushed_block "Block pushed along keyframes" 40
py=python3
[ -x /usr/bin/python3 ] && py=/usr/bin/python3
mkdir -p "$root/docs"
"$py" "$root/scripts/contact_sheet.py" "$root/docs/contact_sheet.png" "${items[@]}"
