#!/usr/bin/env bash
# floe on CPU-only nodes: one MPI rank per task, OpenMP threads per rank.
#   sbatch [--nodes=N --ntasks-per-node=R --cpus-per-task=T] runs/slurm/cpu.sbatch SCENE OUT [floe options]
# FLOE: the floe binary (default: floe on PATH).
#SBATCH --job-name=floe-cpu
#SBATCH --ntasks=2
#SBATCH --cpus-per-task=1
#SBATCH --time=01:00:00
#SBATCH --output=floe-cpu-%j.log
set -euo pipefail
scene=$1 out=$2
shift 2
export OMP_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1} OMP_PROC_BIND=close OMP_PLACES=cores
srun --mpi=pmix "${FLOE:-floe}" run "$scene" --out "$out" --backend cpu --quiet "$@"
