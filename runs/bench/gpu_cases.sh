#!/usr/bin/env bash
# Validation cases on the GPU machine, which has no h5py to read them: each run's scene
# is written here, run there, and analysed here from what comes back.
#   here:   validate.py BIN --cases rayleigh_taylor --main-only --scenes-only --work .device/cases
#   there:  bash .device/run.sh bash runs/bench/gpu_cases.sh .device/cases [RANKS]   (carry .device)
#   here:   tar xf FILES_AT/cases.tar -C WORK; validate.py BIN --cases rayleigh_taylor --main-only \
#             --reuse --work WORK/cases --backend cuda --doc WORK/page.md
# Each run has LIMIT seconds (default 60); its log beside it; one tar comes back.
set -u
dir=$1 ranks=${2:-1}
out=${OUT:-/tmp/gpu_cases}
mkdir -p "$out/cases"
nvidia-smi -L
for scene in "$dir"/*/scene.yaml; do
  tag=$(basename "$(dirname "$scene")")
  mkdir -p "$out/cases/$tag"
  cp "$scene" "$out/cases/$tag/"
  s0=$(date +%s)
  cmd=(floe run "$scene" --quiet --backend "${BACKEND:-cuda}" --out "$out/cases/$tag/out")
  [ "$ranks" -gt 1 ] && cmd=(mpirun -n "$ranks" "${cmd[@]}")
  timeout "${LIMIT:-60}" "${cmd[@]}" > "$out/cases/$tag/run.log" 2>&1
  echo "$tag: rc $?, $(( $(date +%s) - s0 )) s"
done
tar cf "$out/cases.tar" -C "$out" cases && rm -rf "$out/cases"
