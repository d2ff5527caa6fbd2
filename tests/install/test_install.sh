#!/usr/bin/env bash
# The install as a cluster user meets it: cmake --install into a prefix, the
# prefix moved elsewhere (relocatable), then module use, module load floe
# (Debian's lmod) and a 2-rank run of an installed scene from another folder.
#   tests/install/test_install.sh BUILD_DIR MPIEXEC NUMPROC_FLAG
set -eo pipefail
build=$1
mpiexec=$2
np=$3
init=/usr/share/lmod/lmod/init/bash
if [ ! -f "$init" ]; then echo "install: lmod is not installed (Debian: lmod)"; exit 77; fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/first" > "$work/install.log"
mv "$work/first" "$work/moved"
prefix=$work/moved
# shellcheck disable=SC1090
source "$init"
module use "$prefix/share/modulefiles"
module load floe
[ "$(command -v floe)" = "$prefix/bin/floe" ] || { echo "install: floe on PATH is $(command -v floe)"; exit 1; }
[ "$FLOE_ROOT" = "$prefix" ] || { echo "install: FLOE_ROOT is $FLOE_ROOT"; exit 1; }
whatis=$(module whatis floe 2>&1)
[[ $whatis == *"MPI: "* ]] || { echo "install: the module does not name its MPI: $whatis"; exit 1; }
version=$(floe --version)
[[ $version == "floe: 0.1.0"* ]] || { echo "install: floe --version says: $version"; exit 1; }
scene=$FLOE_ROOT/share/floe/runs/validation/hydrostatic.yaml
[ -f "$FLOE_ROOT/share/floe/runs/slurm/gpu.sbatch" ] || { echo "install: no Slurm scripts"; exit 1; }
[ -f "$FLOE_ROOT/share/floe/scripts/plot_study.py" ] || { echo "install: no plot script"; exit 1; }
mkdir "$work/elsewhere" && cd "$work/elsewhere"
"$mpiexec" "$np" 2 floe run "$scene" --steps 2 --quiet --out run > run.log 2>&1 || { cat run.log; exit 1; }
[ -f run/diagnostics.csv ] && [ "$(wc -l < run/diagnostics.csv)" -eq 3 ] ||
  { echo "install: the run wrote no diagnostics"; cat run.log; exit 1; }
module unload floe
echo "install: ok"
