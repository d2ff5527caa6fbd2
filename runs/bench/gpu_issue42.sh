#!/usr/bin/env bash
# One device call (under 10 minutes) for issue 42 on the GPU: what APIC costs
# against FLIP on the 64^3 dam break (transfer.sh), the filled volume over its
# first value per transfer (volume.sh), and the accuracy studies (run_all.sh, 2
# ranks sharing the card). The floating block's scenes are written beforehand
# into .device/ (the device's python has no numpy), and its bodies.csv come back
# to be read here:
#   for n in 24 32; do ...Floating().scene(n)... > .device/block_$n.yaml; done
#   bash .device/run.sh bash runs/bench/gpu_issue42.sh
set -u
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
out=${OUT:-/tmp/gpu_issue42}
mkdir -p "$out/bodies"
nvidia-smi -L
floe=$(command -v floe)
t0=$(date +%s)
bash "$here/transfer.sh" 3 cuda "$floe" 60 > "$out/transfer.log" 2>&1
echo "transfer: rc $?, t = $(( $(date +%s) - t0 )) s"
cp "$here"/results/setting_flip_transfer_*cuda.md "$out/"
OMP_NUM_THREADS=4 VOLUME_BLOCKS="$root/.device" VOLUME_KEEP="$out/bodies" \
  timeout 240 bash "$here/volume.sh" cuda "$floe" "flip apic" > "$out/volume.log" 2>&1
echo "volume: rc $?, t = $(( $(date +%s) - t0 )) s"
cp "$here"/results/volume_*cuda.md "$out/" 2> /dev/null
timeout 200 bash "$root/runs/study/run_all.sh" "$floe" cuda 2 > "$out/studies.log" 2>&1
echo "studies: rc $?, t = $(( $(date +%s) - t0 )) s"
tar cf "$out/accuracy.tar" -C "$root" docs/accuracy/dam_break docs/accuracy/floating_body \
  docs/accuracy/oil_drop docs/accuracy/spin -C "$out" bodies
rm -rf "$out/bodies"
cat "$out"/setting_flip_transfer_*cuda.md "$out"/volume_*cuda.md 2> /dev/null
tail -n 5 "$out/studies.log"
