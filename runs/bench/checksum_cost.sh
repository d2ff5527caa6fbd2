#!/usr/bin/env bash
# What the frames' and checkpoints' checksums cost: h5::row_checksum over a 10M-particle
# frame's columns on one core (the rank's share is hashed by that rank, so this is the
# cost per rank for 10M particles a rank). Writes results/checksum_<device>.md.
#   runs/bench/checksum_cost.sh [PARTICLES]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
bin=$(mktemp -d)/checksum_cost
g++ -std=c++17 -O2 -march=x86-64-v3 -I"$root/src" -I/usr/include/hdf5/openmpi \
  -I/usr/lib/x86_64-linux-gnu/openmpi/include "$here/checksum_cost.cpp" "$root/src/io/hdf5_io.cpp" \
  -o "$bin" $(pkg-config --libs hdf5-openmpi) -lmpi
device="CPU $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | sed 's/.*: //; s/ \+/ /g')"
out="$here/results/checksum_$(nproc)_cores.md"
{
  echo "# Checksums of a frame's particle columns, one core ($device)"
  echo
  echo "\`runs/bench/checksum_cost.sh\`, best of 5."
  echo
  echo "| particles | MB hashed | s | GB/s | sum |"
  echo "|---|---|---|---|---|"
  "$bin" "${1:-10000000}"
} | tee "$out"
