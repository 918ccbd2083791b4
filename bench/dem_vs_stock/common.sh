# shellcheck shell=bash
# Shared by bench/dem_vs_stock/run.sh, integrator.sh and sleep.sh (sourced after `here` is set):
# the project root, the work folder (the script's first argument, default
# build/bench/dem_vs_stock), the movbed executable (MOVBED, default build/bin/movbed; a relative
# path made absolute, since the runs cd into their folders), MPI allowed as root, and one OpenMP
# thread unless a run asks for more. need_bed: stop unless run.sh has packed bed.restart.
root=$(cd "$here/../.." && pwd)
work=${1:-$root/build/bench/dem_vs_stock}
movbed=${MOVBED:-$root/build/bin/movbed}
[[ "$movbed" == */* && "$movbed" != /* ]] && movbed=$PWD/$movbed
script=$(basename "$0")
[[ -x "$movbed" ]] || { echo "$script: no movbed at $movbed (scripts/build.sh first)" >&2; exit 1; }
if [[ $(id -u) -eq 0 ]]; then export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1; fi
export OMP_NUM_THREADS=1
need_bed() {
  [[ -f "$work/bed.restart" ]] ||
    { echo "$script: no $work/bed.restart (run bench/dem_vs_stock/run.sh first)" >&2; exit 1; }
}
