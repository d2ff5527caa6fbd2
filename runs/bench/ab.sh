#!/usr/bin/env bash
# Two or more floe builds on one scene, alternating (A B A B ...), so that the
# machine's drift falls on all of them alike: per build, the minimum and mean
# over the rounds of the median ms/step and of each stage's mean ms. Builds
# nothing: give it the binaries.
#   runs/bench/ab.sh ROUNDS BACKEND BINARY BINARY... [-- SCENE [STEPS]]
# Default scene: runs/bench/dam_break_64.yaml, 25 steps (median after 5).
set -euo pipefail
[ $# -ge 4 ] || { echo "usage: $0 ROUNDS BACKEND BINARY BINARY... [-- SCENE [STEPS]]" >&2; exit 2; }
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
source "$here/common.sh"
rounds=$1 backend=$2
shift 2
bins=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do bins+=("$1"); shift; done
[ $# -gt 0 ] && shift
scene=${1:-$root/runs/bench/dam_break_64.yaml}
steps=${2:-25}
mkdir -p "$here/results"
out="$here/results/ab_${tag}_${backend}.md"
tmp=$(mktemp -d)
for r in $(seq "$rounds"); do
  for b in "${bins[@]}"; do
    log="$tmp/run.log"
    rm -rf "$tmp/out"
    "$b" run "$scene" --backend "$backend" --quiet --no-frames --steps "$steps" --out "$tmp/out" \
      > "$log" 2>&1 || { echo "$b failed: $(tail -n 1 "$log")" >&2; exit 1; }
    echo "$b step $(median "$tmp/out/diagnostics.csv" 9 5)" >> "$tmp/rows"
    # Stage lines: name, paper reference, mean ms, share, "%".
    awk -v b="$b" '/^[a-z_0-9]+ +(-|Alg|Eq|Sec)/{print b, $1, $(NF-2)}' "$log" >> "$tmp/rows"
  done
done
{
  echo "# A/B: $(basename "$scene") on $device, backend $backend ($(date -u +%Y-%m-%d))"
  echo
  echo "$rounds rounds, the builds alternating; ms: median ms/step (step) and stage means, minimum (mean) over the rounds."
  echo
  for i in "${!bins[@]}"; do echo "- build $((i + 1)): ${bins[$i]}"; done
  echo
  printf '| stage |'; for i in "${!bins[@]}"; do printf ' build %d |' $((i + 1)); done; echo
  printf '|---|'; for _ in "${bins[@]}"; do printf -- '---|'; done; echo
  awk '{k=$1 SUBSEP $2; if (!(k in lo) || $3 < lo[k]) lo[k] = $3; s[k] += $3; c[k]++
        if (!($2 in seen)) { seen[$2] = 1; order[++n] = $2 } if (!($1 in bs)) { bs[$1] = 1; bin[++m] = $1 } }
       END { for (i = 1; i <= n; i++) { line = "| " order[i] " |"
               for (j = 1; j <= m; j++) { k = bin[j] SUBSEP order[i]
                 line = line sprintf(" %.2f (%.2f) |", lo[k], s[k] / c[k]) }
               print line } }' "$tmp/rows"
} | tee "$out"
rm -rf "$tmp"
