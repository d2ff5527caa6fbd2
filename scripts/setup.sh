#!/usr/bin/env bash
# Installs floe's dependencies from Debian's packages (as root, or through sudo)
# and builds it into build/. The CUDA backend is built when nvcc is found.
#   scripts/setup.sh [--tests]   --tests: also what the test suite uses (clang for
#                                the fuzzer, Slurm and munge for the job tests,
#                                matplotlib for the study plots, h5py for the
#                                validation cases, lmod for the
#                                install test)
#   scripts/setup.sh --list      prints the build's packages (what the ctest entry
#                                `packages` holds every header and library against)
set -euo pipefail
cd "$(dirname "$0")/.."
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO=sudo; fi
packages="cmake g++ make pkg-config libopenmpi-dev openmpi-bin petsc-dev libhdf5-openmpi-dev
          libeigen3-dev libgtest-dev libyaml-cpp-dev libopenvdb-dev libboost-dev libpng-dev"
if [ "${1:-}" = "--list" ]; then echo $packages; exit 0; fi
if [ "${1:-}" = "--tests" ]; then packages="$packages clang slurm-wlm munge python3-matplotlib python3-h5py lmod"; fi
# shellcheck disable=SC2086
if ! dpkg -s $packages >/dev/null 2>&1; then
  $SUDO apt-get update -q
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q $packages
fi
cuda=()
if [ -x /usr/local/cuda/bin/nvcc ]; then cuda=(-DCMAKE_CUDA_COMPILER=/usr/local/cuda/bin/nvcc); fi
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "${cuda[@]}"
cmake --build build -j "$(nproc)"
