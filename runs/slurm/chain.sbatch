#!/usr/bin/env bash
# A run longer than the time limit, as a chain of links: every rank gets
# SIGTERM some minutes before the limit, floe finishes its step, writes a
# checkpoint and exits 75; the job then requeues itself and the next link
# continues from the newest checkpoint in OUT. At most FLOE_MAX_LINKS links.
#   sbatch [--time=...] runs/slurm/chain.sbatch SCENE OUT [floe options]
# FLOE: the floe binary (default: floe on PATH).
#SBATCH --job-name=floe-chain
#SBATCH --ntasks=2
#SBATCH --cpus-per-task=1
#SBATCH --time=04:00:00
#SBATCH --signal=TERM@300
#SBATCH --requeue
#SBATCH --open-mode=append
#SBATCH --output=floe-chain-%j.log
set -uo pipefail
scene=$1 out=$2
shift 2
export OMP_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}
link=${SLURM_RESTART_COUNT:-0}
restart=()
if ls "$out"/checkpoints/ckpt_*.h5 > /dev/null 2>&1; then restart=(--restart "$out"); fi
echo "floe chain: link $link of job $SLURM_JOB_ID ${restart[*]}"
srun --mpi=pmix "${FLOE:-floe}" run "$scene" --out "$out" --quiet "$@" "${restart[@]}"
rc=$?
if [ $rc -eq 75 ] && [ "$link" -lt "${FLOE_MAX_LINKS:-20}" ]; then
  echo "floe chain: link $link stopped with a checkpoint; requeueing"
  scontrol requeue "$SLURM_JOB_ID"
  exit 0
fi
echo "floe chain: link $link ended with exit code $rc"
exit $rc
