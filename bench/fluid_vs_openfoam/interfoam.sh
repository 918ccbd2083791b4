#!/usr/bin/env bash
# bench/fluid_vs_openfoam/interfoam.sh: the OpenFOAM (interFoam 1912, Debian) half of the
# dam-break benchmark. Copies the laminar damBreak tutorial, replaces its mesh by one block
# (tank 0.584 m x 0.584 m, N x N cells, one cell thick, no obstacle), puts the Martin & Moyce
# water column x in [0, 0.1461], y in [0, 0.292], keeps the tutorial's physics and solver
# settings, runs blockMesh, setFields, interFoam serially (fields every 0.005 s), writes
# OUTDIR/summary.txt (cells, steps, execution_time_s, cost_per_cell_step_s) and, through
# interfoam_front.py, OUTDIR/front.csv with the Martin & Moyce deviation.
# Usage: bench/fluid_vs_openfoam/interfoam.sh OUTDIR N END_TIME   (needs install-deps.sh --bench)
set -euo pipefail
[[ $# -eq 3 ]] || { echo "usage: $0 OUTDIR N END_TIME" >&2; exit 2; }
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
out=$1 n=$2 end=$3
source "$here/interfoam_tank.sh"

if [[ -e "$out/system/controlDict" ]]; then rm -rf "$out"; fi # a previous run of this script
if [[ -d "$out" && -n "$(ls -A "$out")" ]]; then echo "interfoam.sh: $out not empty" >&2; exit 1; fi
# One block, scale 0.146 as in the tutorial: 4 x 4 x 0.1 -> 0.584 m x 0.584 m x 0.0146 m.
interfoam_tank "$out" "$n" "$n" 4 4 0.1 0.146
cd "$out"
sed -i 's|^\( *box\).*;|\1 (0 0 -1) (0.1461 0.292 1);|' system/setFieldsDict
# endTime, writes every 0.005 s of simulated time; drop the tutorial's per-step sampling
# (it writes VTK sets every time step, which is not part of the solver cost).
sed -i -e "s|^endTime .*|endTime         $end;|" \
       -e 's|^writeControl .*|writeControl    adjustableRunTime;|' \
       -e 's|^writeInterval .*|writeInterval   0.005;|' \
       -e 's|^#sinclude.*sampling.*|// sampling removed by interfoam.sh|' system/controlDict

echo "interfoam.sh: tutorial settings kept (system/fvSolution, system/controlDict):"
grep -E '^\s*(nAlphaCorr|nAlphaSubCycles|cAlpha|MULESCorr|nLimiterIter|momentumPredictor|nOuterCorrectors|nCorrectors|nNonOrthogonalCorrectors)\s' system/fvSolution
grep -E '^(deltaT|adjustTimeStep|maxCo|maxAlphaCo|maxDeltaT|endTime|writeControl|writeInterval)\s' system/controlDict
grep -E '^\s*box\s' system/setFieldsDict

blockMesh > log.blockMesh 2>&1
checkMesh > log.checkMesh 2>&1
setFields > log.setFields 2>&1
postProcess -func writeCellCentres -time 0 > log.writeCellCentres 2>&1
t0=$(date +%s.%N)
interFoam > log.interFoam 2>&1
t1=$(date +%s.%N)

cells=$(awk '$1 == "cells:" {print $2; exit}' log.checkMesh)
steps=$(grep -c '^Time = ' log.interFoam)
exec_s=$(awk '/^ExecutionTime =/ {t = $3} END {print t}' log.interFoam)
grep -q '^End' log.interFoam || { echo "interfoam.sh: interFoam did not finish (log.interFoam)" >&2; exit 1; }
cost=$(awk -v t="$exec_s" -v c="$cells" -v s="$steps" 'BEGIN {printf "%.4g", t / (c * s)}')
wall=$(awk -v a="$t0" -v b="$t1" 'BEGIN {printf "%.3f", b - a}')
printf 'cells %s\nsteps %s\nexecution_time_s %s\ncost_per_cell_step_s %s\nwall_s %s\n' \
  "$cells" "$steps" "$exec_s" "$cost" "$wall" > summary.txt
echo "interfoam.sh: $out/summary.txt (wall $(awk -v a="$t0" -v b="$t1" 'BEGIN {printf "%.1f", b - a}') s):"
cat summary.txt
/usr/bin/python3 "$here/interfoam_front.py" "$out" --mm
