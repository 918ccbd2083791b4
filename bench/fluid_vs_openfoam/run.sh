#!/usr/bin/env bash
# bench/fluid_vs_openfoam: movbed's fluid against OpenFOAM interFoam (Debian's openfoam 1912)
# on the same dam break, side by side in one command:
#   1. REPEATS times, alternating: interFoam's damBreak tutorial on one N x N block (tank
#      0.584 m, no obstacle, Martin & Moyce column a = 0.1461 m, 2a high; interfoam.sh), serial,
#      to T seconds; then cases/dam_break with movbed on the same grid, physics and simulated
#      time, serial: THINC/WLIC VOF (the default) and donor-cell VOF with the default TVD-limited
#      momentum advection and one pressure solve per step (`projections 1`, the default), THINC
#      with plain QUICK, and THINC with the old scheme of three solves per step (`projections 3`);
#   2. the speed-against-error map: both codes once at each of the resolutions RES (interFoam,
#      movbed's default THINC run): wall time against front deviation, plotted to
#      docs/benchmarks/speed_vs_error.png;
#   3. movbed on a 3-D box at 32^3, 64^3, 128^3 (in.box3d, 40 fixed steps), serial; the largest
#      box REPEATS times serial, at 2 ranks and at 2 threads (`threads` from OMP_NUM_THREADS),
#      alternating: cost per cell-step, stage shares, PCG iterations, the scaling ratios;
#   4. report.py: the tables, written to docs/benchmarks/fluid.md; the last line is
#      `speedup_vs_interfoam: X`: interFoam's wall time over that of the fastest movbed run at
#      equal or better front error, median over the repeats (report.py).
# Usage: bench/fluid_vs_openfoam/run.sh [work-folder]   (default build/bench/fluid_vs_openfoam)
# Environment: N (default 144), T (default 0.26 s), CFL (movbed; default 1.0, interFoam's maxCo
# with the same definition), REPEATS (2), RES ("48 96 144 192"), BOX ("32 64 128"), MOVBED
# (default build/bin/movbed).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
work=${1:-$root/build/bench/fluid_vs_openfoam}
movbed=${MOVBED:-$root/build/bin/movbed}
[[ "$movbed" == */* && "$movbed" != /* ]] && movbed=$PWD/$movbed  # runs cd into their folders
n=${N:-144} t_end=${T:-0.26} cfl=${CFL:-1.0} box=${BOX:-32 64 128} repeats=${REPEATS:-2}
res=${RES:-48 96 144 192}
[[ -x "$movbed" ]] || { echo "run.sh: no movbed at $movbed (scripts/build.sh first)" >&2; exit 1; }
bash "$root/scripts/install-deps.sh" --bench
export OMP_NUM_THREADS=1
if [[ $(id -u) -eq 0 ]]; then export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1; fi
mkdir -p "$work"

# movbed_dam DIR N VOF MOMENTUM PROJECTIONS: one movbed dam break, its wall time and front
movbed_dam() {
  local dir=$1 cells=$2 vof=$3 momentum=$4 projections=$5
  rm -rf "$dir" && mkdir -p "$dir"
  local t0 t1
  t0=$(date +%s.%N)
  (cd "$dir" && "$movbed" -in "$root/cases/dam_break/in.dam_break" -var N "$cells" -var vof "$vof" \
     -var momentum "$momentum" -var T "$t_end" -var cfl "$cfl" -var tol 1e-8 \
     -var projections "$projections" -var out dam -echo none -log log.movbed > stdout.txt)
  t1=$(date +%s.%N)
  awk -v a="$t0" -v b="$t1" 'BEGIN {printf "wall_s %.3f\n", b - a}' > "$dir/summary.txt"
  /usr/bin/python3 "$root/tools/dam_break_front.py" "$dir/dam" --out "$dir/front.csv"
  grep "fix movbed/fluid: [0-9]" "$dir/stdout.txt"
}

for ((r = 1; r <= repeats; ++r)); do
  echo "== repeat $r of $repeats: interFoam damBreak, $n x $n cells, to $t_end s"
  "$here/interfoam.sh" "$work/r$r/interfoam" "$n" "$t_end"
  for run in thinc_tvd_1 donor_tvd_1 thinc_quick_1 thinc_tvd_3; do
    IFS=_ read -r vof momentum projections <<< "$run"
    echo "== repeat $r: movbed dam break (vof $vof, momentum $momentum, projections" \
         "$projections), $n x $n cells, to $t_end s"
    movbed_dam "$work/r$r/movbed_$run" "$n" "$vof" "$momentum" "$projections"
  done
done

for nr in $res; do
  echo "== speed against error: interFoam and movbed at $nr x $nr cells"
  "$here/interfoam.sh" "$work/res/interfoam_$nr" "$nr" "$t_end"
  movbed_dam "$work/res/movbed_$nr" "$nr" thinc tvd 1
done

largest=${box##* }
specs=()
for nb in $box; do [[ "$nb" == "$largest" ]] || specs+=("$nb:1:1:1"); done
# the largest box serial, at 2 ranks and at 2 threads, REPEATS times alternating
for ((r = 1; r <= repeats; ++r)); do specs+=("$largest:1:1:$r" "$largest:2:1:$r" "$largest:1:2:$r"); done
for spec in "${specs[@]}"; do
  IFS=: read -r cells ranks threads r <<< "$spec"
  echo "== movbed 3-D box $cells^3, $ranks rank(s), $threads thread(s), repeat $r"
  dir="$work/box_${cells}_np${ranks}_t${threads}_r$r"
  rm -rf "$dir" && mkdir -p "$dir"
  launch=()
  ((ranks > 1)) && launch=(mpiexec -np "$ranks")
  (cd "$dir" && OMP_NUM_THREADS=$threads "${launch[@]}" "$movbed" -in "$here/in.box3d" \
     -var N "$cells" -echo none -log log.movbed > stdout.txt)
  grep "fix movbed/fluid: [0-9]" "$dir/stdout.txt"
done

/usr/bin/python3 "$here/report.py" "$work" --cells "$n" --time "$t_end" --cfl "$cfl" \
  --repeats "$repeats" --res $res --box $box --markdown "$root/docs/benchmarks/fluid.md" \
  --plot "$root/docs/benchmarks/speed_vs_error.png"
