#!/usr/bin/env bash
# bench/fluid_vs_openfoam: movbed's fluid against OpenFOAM interFoam (Debian's openfoam 1912)
# on the same dam break, side by side in one command:
#   1. interFoam's damBreak tutorial on one N x N block (tank 0.584 m, no obstacle, Martin &
#      Moyce column a = 0.1461 m, 2a high; interfoam.sh), serial, to T seconds;
#   2. cases/dam_break with movbed on the same N x N grid, the same physics and simulated time,
#      serial: THINC/WLIC VOF (the default) and donor-cell VOF with the default TVD-limited
#      momentum advection, and THINC with plain QUICK (the scheme the limiter replaced);
#   3. movbed on a 3-D box at 32^3, 64^3, 128^3 (in.box3d, 40 fixed steps): cost per cell-step
#      and the pressure solve's share;
#   4. report.py: the table (wall time, steps, time per cell-step, front deviation against
#      Martin & Moyce for each), written to docs/benchmarks/fluid.md; the last line is
#      `speedup_vs_interfoam: X`: interFoam's wall time over that of the fastest movbed run at
#      equal or better front error (report.py).
# Usage: bench/fluid_vs_openfoam/run.sh [work-folder]   (default build/bench/fluid_vs_openfoam)
# Environment: N (default 144), T (default 0.26 s), CFL (movbed; default 1.0, interFoam's maxCo
# with the same definition), BOX ("32 64 128"), MOVBED (default build/bin/movbed).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
work=${1:-$root/build/bench/fluid_vs_openfoam}
movbed=${MOVBED:-$root/build/bin/movbed}
[[ "$movbed" == */* && "$movbed" != /* ]] && movbed=$PWD/$movbed  # runs cd into their folders
n=${N:-144} t_end=${T:-0.26} cfl=${CFL:-1.0} box=${BOX:-32 64 128}
[[ -x "$movbed" ]] || { echo "run.sh: no movbed at $movbed (scripts/build.sh first)" >&2; exit 1; }
bash "$root/scripts/install-deps.sh" --bench
export OMP_NUM_THREADS=1
mkdir -p "$work"

echo "== interFoam damBreak, $n x $n cells, to $t_end s"
"$here/interfoam.sh" "$work/interfoam" "$n" "$t_end"

for run in thinc_tvd donor_tvd thinc_quick; do
  vof=${run%_*} momentum=${run#*_}
  echo "== movbed dam break (vof $vof, momentum $momentum), $n x $n cells, to $t_end s"
  dir="$work/movbed_$run"
  rm -rf "$dir" && mkdir -p "$dir"
  t0=$(date +%s.%N)
  (cd "$dir" && "$movbed" -in "$root/cases/dam_break/in.dam_break" -var N "$n" -var vof "$vof" \
     -var momentum "$momentum" -var T "$t_end" -var cfl "$cfl" -var tol 1e-8 -var out dam \
     -echo none -log log.movbed > stdout.txt)
  t1=$(date +%s.%N)
  awk -v a="$t0" -v b="$t1" 'BEGIN {printf "wall_s %.3f\n", b - a}' > "$dir/summary.txt"
  /usr/bin/python3 "$root/tools/dam_break_front.py" "$dir/dam" --out "$dir/front.csv"
  grep "fix movbed/fluid: [0-9]" "$dir/stdout.txt"
done

for nb in $box; do
  echo "== movbed 3-D box $nb^3"
  dir="$work/box_$nb"
  rm -rf "$dir" && mkdir -p "$dir"
  (cd "$dir" && "$movbed" -in "$here/in.box3d" -var N "$nb" -echo none -log log.movbed \
     > stdout.txt)
  grep "fix movbed/fluid: [0-9]" "$dir/stdout.txt"
done

/usr/bin/python3 "$here/report.py" "$work" --cells "$n" --time "$t_end" --cfl "$cfl" \
  --box $box --markdown "$root/docs/benchmarks/fluid.md"
