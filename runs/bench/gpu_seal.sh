#!/usr/bin/env bash
# One device call: what the search for sealed liquid costs on the GPU's mesh
# and obstacle scenes (flow.sh's four, 200 steps), the search every step
# (FLOE_SEAL_EVERY=1), every 8 steps (the default) and once (1000000), two
# alternated rounds; the tables to $OUT/seal.md.
#   bash .device/run.sh bash runs/bench/gpu_seal.sh
set -u
here=$(cd "$(dirname "$0")" && pwd)
out=${OUT:-/tmp/gpu_seal}
mkdir -p "$out"
nvidia-smi -L | tee "$out/seal.md"
for round in 1 2; do
  for every in 1 8 1000000; do
    echo "## round $round, FLOE_SEAL_EVERY=$every" | tee -a "$out/seal.md"
    FLOE_SEAL_EVERY=$every timeout 100 bash "$here/flow.sh" cuda "$(command -v floe)" 200 2>&1 \
      | grep '^|' | tee -a "$out/seal.md"
  done
done
