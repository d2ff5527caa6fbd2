#!/usr/bin/env bash
# floe on GPU nodes: one MPI rank per GPU (floe gives rank r of a node its r-th
# visible GPU), a few cores per rank for the host side of the pressure solve.
#   sbatch [--nodes=N --ntasks-per-node=G --gpus-per-node=G] runs/slurm/gpu.sbatch SCENE OUT [floe options]
# FLOE: the floe binary (default: floe on PATH).
#SBATCH --job-name=floe-gpu
#SBATCH --nodes=1
#SBATCH --ntasks-per-node=4
#SBATCH --gpus-per-node=4
#SBATCH --cpus-per-task=8
#SBATCH --time=04:00:00
#SBATCH --output=floe-gpu-%j.log
set -euo pipefail
scene=$1 out=$2
shift 2
export OMP_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}
srun --mpi=pmix --gpu-bind=none "${FLOE:-floe}" run "$scene" --out "$out" --backend cuda --quiet "$@"
