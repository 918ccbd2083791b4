#!/usr/bin/env bash
# Runs the packing demo and draws the bed.
# Usage: cases/packing/run.sh [output-folder]     (default: build/cases/packing)
# Environment: MOVBED (the executable, default build/bin/movbed), NP (MPI ranks, default 1),
#              SETTLE_TIME (simulated seconds of settling, default 0.8).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
out=${1:-$root/build/cases/packing}
movbed=${MOVBED:-$root/build/bin/movbed}
[[ "$movbed" == */* && "$movbed" != /* ]] && movbed=$PWD/$movbed  # runs cd into their folders
np=${NP:-1}
settle_time=${SETTLE_TIME:-0.8}

if [[ ! -x "$movbed" ]]; then
  echo "run.sh: no movbed executable at $movbed (build first: scripts/build.sh)" >&2
  exit 1
fi
if [[ $(id -u) -eq 0 ]]; then
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
fi

mkdir -p "$out/post"
cp "$here"/in.packing "$here"/pair_*.in "$out/"
cp -r "$here/data" "$out/"
cd "$out"
echo "packing demo: $np rank(s), ${settle_time} s of settling, output in $out"
start=$(date +%s)
mpirun -np "$np" "$movbed" -in in.packing -var settle_time "$settle_time" -log log.liggghts \
  | grep -E --line-buffered "^ +Step|^ +[0-9]+ |ERROR|WARNING: .*lost|inserted [0-9]+"
echo "simulation took $(( $(date +%s) - start )) s"
/usr/bin/python3 "$root/tools/plot_bed.py" --spheres post/spheres.txt --clumps post/clumps.txt \
  --energy post/energy.txt --dt 3.5e-5 --classes "1-4:40 mm,5-8:70 mm,9-12:120 mm" \
  --title "Packing demo" --out bed.png --summary summary.txt
echo "picture of the packed bed: $out/bed.png"
