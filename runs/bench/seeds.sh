#!/usr/bin/env bash
# One validation case, two builds side by side, each with seeds 1-4 (or SEEDS): the seeding's
# jitter scatters one run's result (the Rayleigh-Taylor rate by 1-2 %, the sloshing
# frequency by about 0.5 %), so a build is judged by the mean of its seeds.
# validate.py's case at every resolution, --main-only with --set flip.seed=S.
# Prints each run and the signed error of the seeds' mean per resolution; writes
# results/seeds_<case>_<device>_<backend>[_SUFFIX].md.
#   runs/bench/seeds.sh BACKEND CASE BASE NEW [SEEDS]
# BASE and NEW: a binary, or one binary with settings, BIN@KEY=VALUE[@KEY=VALUE...]
# (two settings of one build). RES=N,M runs those resolutions (the case's own or a finer
# one). ROWS=FILE tabulates the runs listed in an earlier table's file instead of running them.
set -euo pipefail
backend=$1 case=$2 base=$3 new=$4 seeds=${5:-"1 2 3 4"}
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
source "$here/common.sh"
python=$(command -v /usr/bin/python3 || command -v python3)  # numpy and h5py
out="$here/results/seeds_${case}_${tag}_${backend}${SUFFIX:+_$SUFFIX}.md"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
rows="$work/rows.txt"
if [ -n "${ROWS:-}" ]; then
  awk '/^```/ {f = !f; next} f' "$ROWS" > "$rows"
  seeds=$(awk '{print $2}' "$rows" | sort -un | tr '\n' ' ' | sed 's/ $//')
else
  for s in $seeds; do
    for which in base new; do
      spec=$base; [ "$which" = new ] && spec=$new
      IFS=@ read -r -a parts <<< "$spec"
      bin=${parts[0]} sets=()
      for kv in "${parts[@]:1}"; do sets+=(--set "$kv"); done
      OMP_NUM_THREADS=${OMP_NUM_THREADS:-2} "$python" "$root/runs/validation/validate.py" "$bin" \
        --cases "$case" --main-only --set flip.seed="$s" "${sets[@]}" --backend "$backend" \
        ${RES:+--resolutions "$RES"} \
        --work "$work/$which/$s" --doc "$work/$which/$s/page.md" | tee "$work/log"
      # Its lines: "CASE N  value V reference R error ...".
      awk -v w="$which" -v s="$s" -v c="$case" '$1 == c && $3 == "value" {print w, s, $2, $4, $6}' \
        "$work/log" >> "$rows"
    done
  done
fi
{
  echo "# $case, two builds (or settings), seeds $seeds ($device, $backend backend, $(date -u +%F))"
  echo
  echo "base: \`$base\`; new: \`$new\`. validate.py's case $case with --set flip.seed=S;"
  echo "the error is the seeds' mean value against the reference (signed) with the mean's"
  echo "standard error (the seeds' standard deviation over the root of their number), the"
  echo "seeds' range beside it."
  echo
  echo "| resolution | base: mean error ± its standard error (range) | new: mean error ± its standard error (range) |"
  echo "|---|---|---|"
  for n in $(awk '{print $3}' "$rows" | sort -un); do
    cellf() {
      awk -v w="$1" -v n="$n" '$1 == w && $3 == n {s += $4; q += $4 * $4; r = $5; k++; if (k == 1 || $4 < lo) lo = $4; if (k == 1 || $4 > hi) hi = $4}
        END {m = s / k; sd = k > 1 ? sqrt((q - k * m * m) / (k - 1)) : 0
             printf "%+.2f ± %.2f %% (%+.2f to %+.2f)", 100 * (m - r) / r, 100 * sd / sqrt(k) / r, 100 * (lo - r) / r, 100 * (hi - r) / r}' "$rows"
    }
    echo "| $n | $(cellf base) | $(cellf new) |"
  done
  echo
  echo "Runs (build, seed, resolution, value, reference):"
  echo
  echo '```'
  cat "$rows"
  echo '```'
} | tee "$out"
