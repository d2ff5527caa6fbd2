#!/usr/bin/env bash
# One device call (under 10 minutes) for a change to the step under either
# transfer (first made for APIC's conserving step; since 2026-12-25 also for
# the move by the particle's own velocity under FLIP): the CUDA suite on 1 rank
# and, suite by suite, on 2 ranks (gpu_suites.sh); then the step of the build
# before against this one, alternated (ab.sh, one rank), on the 64^3 dam break
# with APIC and with the default FLIP.
#   ../shared/device/pack.sh build/floe build/tests/floe_tests BEFORE/floe_base
#   bash .device/run.sh bash runs/bench/gpu_apic_step.sh
set -u
here=$(cd "$(dirname "$0")" && pwd)
source "$here/common.sh"
suites_first /tmp/gpu_apic_step
sed "s/flip: {ratio: 0.95,/flip: {transfer: apic, ratio: 0.95,/" "$here/dam_break_64.yaml" \
  > "$out/dam_break_64_apic.yaml"
for scene in "$out/dam_break_64_apic.yaml" "$here/dam_break_64.yaml"; do
  name=$(basename "$scene" .yaml)
  echo "== ab $name: $base against $new, t = $(( $(date +%s) - t0 )) s"
  OMP_NUM_THREADS=4 timeout 90 bash "$here/ab.sh" 3 cuda "$base" "$new" -- "$scene" 40 \
    > "$out/ab_$name.log" 2>&1
  echo "rc $?"; tail -n 22 "$out/ab_$name.log"
  cp "$here/results/ab_${tag}_cuda.md" "$out/ab_${name}_${tag}.md" 2> /dev/null
done
rm -f "$out/dam_break_64_apic.yaml"
echo "t = $(( $(date +%s) - t0 )) s"
