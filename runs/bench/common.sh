# Shared by the benchmark and study scripts (source it): the device's name and
# file tag, and the median of a diagnostics.csv column.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
if command -v nvidia-smi >/dev/null && nvidia-smi -L >/dev/null 2>&1; then
  device=$(nvidia-smi --query-gpu=name --format=csv,noheader | head -n 1)
else
  device="CPU $(nproc --all) cores"
fi
cpu=$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//')
tag=$(echo "$device" | tr -c 'A-Za-z0-9\n' '_')

# median CSV COLUMN WARMUP: median of a column over the rows after the warm-up.
median() {
  awk -F, -v w="$3" -v col="$2" 'NR>1+w{print $col}' "$1" | sort -g |
    awk '{a[NR]=$1} END{print (NR%2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2)}'
}

# core_speeds: seconds each core takes for one fixed loop, pinned to it, on one
# line ("core 0 0.22 s, core 1 0.37 s"): on a shared or virtual machine the
# cores need not run alike, and ranks wait for the slowest.
core_speeds() {
  local c t0 t1 line=""
  for c in $(seq 0 $(( $(nproc) - 1 ))); do
    t0=$(date +%s.%N)
    taskset -c "$c" awk 'BEGIN { for (i = 0; i < 1e7; i++) s += i * i }'
    t1=$(date +%s.%N)
    line="${line:+$line, }core $c $(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.2f", b - a }') s"
  done
  echo "$line"
}

# halo_step TRIGGERED RUN STEPS WORK: the 64^3 dam break on 2 ranks [1,1,2] of the
# CUDA backend with FLOE_HALO_TRIGGERED = TRIGGERED, as one table row: the step,
# its halo, the rounds, a round's mean and the allreduces (the slower rank's).
halo_step() {
  local here
  here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
  FLOE_HALO_TRIGGERED=$1 OMP_NUM_THREADS=4 timeout 100 mpirun -n 2 floe run \
    "$here/dam_break_64.yaml" --backend cuda --quiet --no-frames --steps "$3" \
    --set "domain.ranks=[1,1,2]" --out "$4/run_$1_$2" > "$4/step_$1_$2.log" 2>&1
  awk -v b="$1" -v r="$2" '/^step \(sum/ {s = $NF} /of which halo/ {h = $4; n = $5; sub(/\(/, "", n)}
    /of which allreduce/ {a = $4}
    END {printf "| %s | %s | %.3f | %.3f | %d | %.1f | %.3f |\n", b, r, s, h, n, 1000 * h / n, a}' \
    "$4/step_$1_$2.log"
  rm -rf "$4/run_$1_$2"
}

# suites_first OUT: a GPU call's first part, the CUDA suite on 1 rank and suite by
# suite on 2 (gpu_suites.sh, without flow.sh), into $OUT (OUT when unset; exported
# for what follows); then t0 (its start), base and new (the packed build before,
# floe_base, and this one) for the A/B after it.
suites_first() {
  local here
  here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
  out=${OUT:-$1}
  mkdir -p "$out"
  export OUT=$out
  t0=$(date +%s)
  FLOW=0 bash "$here/gpu_suites.sh"
  base=$(command -v floe_base) new=$(command -v floe)
}
