#!/usr/bin/env bash
# bench/dem_vs_stock: movbed's fix multisphere/pgs against stock LIGGGHTS fix multisphere +
# pair gran on the same settled gravel bed, side by side in one command.
#   1. pack a bed of about 5,000 clumps (20 templates: 4 shapes x 40-120 mm, 5-12 spheres)
#      with LIGGGHTS insertion, serially with stock contacts, settle it, write bed.restart
#      (kept and reused while in.pack is unchanged);
#   2. time the same NSTEPS steps from bed.restart with stock (1 and 2 MPI ranks) and with
#      multisphere/pgs (1 and 2 ranks, 2 OpenMP threads, both history modes, and with stock's
#      clump integrator at 1 and 2 threads: what movbed's integrator gains);
#   3. print the table (speed and bulk results side by side), write docs/benchmarks/dem.md.
# Usage: bench/dem_vs_stock/run.sh [work-folder]   (default build/bench/dem_vs_stock)
# Environment: NSTEPS (default 2000), SETTLE_TIME (default 1.0 s), MOVBED, PROFILE=1 (adds a
# perf profile of the serial movbed run to the report).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
work=${1:-$root/build/bench/dem_vs_stock}
movbed=${MOVBED:-$root/build/bin/movbed}
[[ "$movbed" == */* && "$movbed" != /* ]] && movbed=$PWD/$movbed  # runs cd into their folders
nsteps=${NSTEPS:-2000}
settle=${SETTLE_TIME:-1.0}
[[ -x "$movbed" ]] || { echo "run.sh: no movbed at $movbed (scripts/build.sh first)" >&2; exit 1; }
if [[ $(id -u) -eq 0 ]]; then export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1; fi
export OMP_NUM_THREADS=1

mkdir -p "$work"
cp "$here"/in.pack "$here"/in.time "$here"/in.pair_* "$work/"
cp -r "$root/cases/packing/data" "$work/"
cd "$work"
stamp="$(sha1sum in.pack | cut -c1-12)-$settle"
if [[ ! -f bed.restart || "$(cat bed.stamp 2>/dev/null)" != "$stamp" ]]; then
  echo "packing the bed (stock, 1 rank, ${settle} s of settling; a few minutes) ..."
  "$movbed" -in in.pack -var settle_time "$settle" -log log.pack | grep -E "^ +[0-9]+ |inserted"
  echo "$stamp" > bed.stamp
fi

# name ranks clumpfix pairstyle options
runs=(
  "stock          1 multisphere     gran -"
  "stock_np2      2 multisphere     gran -"
  "pgs            1 multisphere/pgs none history_liggghts"
  "pgs_np2        2 multisphere/pgs none history_liggghts"
  "pgs_threads2   1 multisphere/pgs none history_liggghts_threads_2"
  "pgs_reset      1 multisphere/pgs none -"
  "pgs_stockint   1 multisphere/pgs none history_liggghts_integrator_stock"
  "pgs_stockint_threads2 1 multisphere/pgs none history_liggghts_threads_2_integrator_stock"
)
for run in "${runs[@]}"; do
  read -r name np fix pair options <<< "$run"
  options=${options//_/ }
  [[ "$options" == "-" ]] && options=""
  echo "timing $name ($np rank(s), fix $fix $options) ..."
  mpirun --bind-to none -np "$np" "$movbed" -in in.time -var clumpfix "$fix" -var pairstyle "$pair" \
    -var options "$options" -var nsteps "$nsteps" -var tag "$name" -log "log.$name" > /dev/null
done
if [[ "${PROFILE:-0}" == 1 ]] && command -v perf > /dev/null; then
  perf record -o perf.data -- "$movbed" -in in.time -var clumpfix multisphere/pgs \
    -var pairstyle none -var options "history liggghts" -var nsteps "$nsteps" -var tag profile \
    -log log.profile > /dev/null 2>&1 || true
  perf report -i perf.data --no-children --sort dso,symbol 2> /dev/null \
    | grep -E "^ +[0-9]" | sed -E "s/[ -]+$//" | cut -c1-150 | head -15 > profile.txt || true
fi
/usr/bin/python3 "$here/report.py" --workdir . --nsteps "$nsteps" \
  --out "$root/docs/benchmarks/dem.md" --tools "$root/tools"
