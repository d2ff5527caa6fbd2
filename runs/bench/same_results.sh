#!/usr/bin/env bash
# Whether two builds give the same results: each scene on each rank count, a
# few steps, both builds; diagnostics.csv (less its step_ms column), bodies.csv
# and the frames written (every particle's datasets, by id) compared to every printed digit. For changes
# that must not move a result (what a halo round sends, how it is packed).
#   runs/bench/same_results.sh BINARY_A BINARY_B [STEPS] [RANKS] [SCENES...]
# RANKS: rank counts separated by spaces (default "1 2 4"); SCENES: default
# the paper's figures, the default scene and the production scenes.
set -euo pipefail
[ $# -ge 2 ] || { echo "usage: $0 BINARY_A BINARY_B [STEPS] [RANKS] [SCENES...]" >&2; exit 2; }
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
a=$1 b=$2
steps=${3:-6}
ranks=${4:-1 2 4}
shift $(( $# < 4 ? $# : 4 ))
scenes=("$@")
[ ${#scenes[@]} -gt 0 ] || scenes=("$root"/runs/default.yaml "$root"/runs/fig*.yaml \
  "$root"/runs/river.yaml "$root"/runs/paddle_tank.yaml "$root"/runs/pushed_block.yaml)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
differ=0
printf '| scene | ranks | result |\n|---|---|---|\n'
for s in "${scenes[@]}"; do
  for n in $ranks; do
    for side in a b; do
      bin=$a; [ $side = b ] && bin=$b
      rm -rf "$tmp/$side"
      OMP_NUM_THREADS=1 mpirun -n "$n" "$bin" run "$s" --backend cpu --quiet --steps "$steps" \
        --set time.frames=2000 --out "$tmp/$side" > "$tmp/$side.log" 2>&1 || {
        echo "| $(basename "$s") | $n | build $side failed: $(grep -m1 -i error "$tmp/$side.log") |"
        differ=1; continue 2; }
      cut -d, -f1-8,10- "$tmp/$side/diagnostics.csv" > "$tmp/$side.diag"
    done
    what=same
    cmp -s "$tmp/a.diag" "$tmp/b.diag" || what="diagnostics differ"
    if [ -f "$tmp/a/bodies.csv" ] && ! cmp -s "$tmp/a/bodies.csv" "$tmp/b/bodies.csv"; then
      what="$what; bodies.csv differs"
    fi
    for f in "$tmp"/a/frames/*.h5; do
      [ -f "$f" ] || continue
      /usr/bin/python3 "$here/same_frame.py" "$f" "$tmp/b/frames/$(basename "$f")" || {
        what="$what; frame $(basename "$f") differs"; break; }
    done
    [ "$what" = same ] || differ=1
    echo "| $(basename "$s") | $n | $what |"
  done
done
exit $differ
