#!/usr/bin/env bash
# A sweep as a job array: line i of POINTS (counted from 0) holds the floe
# options of point i (e.g. "--set flip.ratio=0.9 --set domain.cell_size=0.02");
# point i writes to OUT/point_i.
#   sbatch --array=0-K runs/slurm/sweep.sbatch SCENE OUT POINTS
# FLOE: the floe binary (default: floe on PATH).
#SBATCH --job-name=floe-sweep
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --time=01:00:00
#SBATCH --output=floe-sweep-%A_%a.log
set -euo pipefail
scene=$1 out=$2 points=$3
i=${SLURM_ARRAY_TASK_ID:?submit with --array}
line=$(sed -n "$((i + 1))p" "$points")
[ -n "$line" ] || { echo "no point $i in $points" >&2; exit 2; }
export OMP_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}
# shellcheck disable=SC2086
srun --mpi=pmix "${FLOE:-floe}" run "$scene" --out "$out/point_$i" --quiet $line
