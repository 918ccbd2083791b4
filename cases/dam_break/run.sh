#!/usr/bin/env bash
# Runs the Martin & Moyce dam break and plots the surge front against the experiment.
# Usage: cases/dam_break/run.sh [N] [output-folder]   (defaults 144, build/cases/dam_break/nN)
# Environment: MOVBED (default build/bin/movbed), NP (ranks, default 1), VOF (thinc|donor|both,
# default both), T (simulated s, default 0.3), CFL (default 0.5).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
n=${1:-144}
out=${2:-$root/build/cases/dam_break/n$n}
movbed=${MOVBED:-$root/build/bin/movbed}
[[ "$movbed" == */* && "$movbed" != /* ]] && movbed=$PWD/$movbed  # runs cd into their folders
np=${NP:-1} t_end=${T:-0.3} cfl=${CFL:-0.5}
schemes=${VOF:-both}
[[ "$schemes" == both ]] && schemes="thinc donor"
[[ -x "$movbed" ]] || { echo "run.sh: no movbed at $movbed (scripts/build.sh first)" >&2; exit 1; }
if [[ $(id -u) -eq 0 ]]; then export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1; fi
for vof in $schemes; do
  dir="$out/$vof"
  mkdir -p "$dir"
  rm -f "$dir"/dam_*.h5
  echo "dam break: $n x $n cells, vof $vof, $t_end s, $np rank(s), output in $dir"
  (cd "$dir" && mpirun -np "$np" "$movbed" -in "$here/in.dam_break" -var N "$n" -var vof "$vof" \
     -var T "$t_end" -var cfl "$cfl" -var out dam -echo none -log log.liggghts \
     | grep -E --line-buffered "^fluid step|^fix movbed|ERROR")
  /usr/bin/python3 "$root/tools/dam_break_front.py" "$dir/dam" --out "$dir/front.csv"
done
/usr/bin/python3 "$root/tools/dam_break_front.py" --plot "$out/front.png" \
  $(for vof in $schemes; do echo "$out/$vof/front.csv"; done)
echo "wrote front.csv per scheme, $out/front.png, dam.xdmf per scheme (ParaView)"
