#!/usr/bin/env bash
# Runs the lid-driven cavity and plots the centre lines against Ghia, Ghia & Shin (1982).
# Usage: cases/cavity/run.sh [Re] [N] [output-folder]   (defaults 100, 128, build/cases/cavity)
# Environment: MOVBED (default build/bin/movbed), NP (ranks, default 1), T (simulated s, default
# 20 for Re <= 100, else 60).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
re=${1:-100} n=${2:-128}
out=${3:-$root/build/cases/cavity/re${re}_n${n}}
movbed=${MOVBED:-$root/build/bin/movbed}
[[ "$movbed" == */* && "$movbed" != /* ]] && movbed=$PWD/$movbed  # runs cd into their folders
np=${NP:-1}
t_end=${T:-$(awk -v r="$re" 'BEGIN {print (r <= 100 ? 20 : 60)}')}
[[ -x "$movbed" ]] || { echo "run.sh: no movbed at $movbed (scripts/build.sh first)" >&2; exit 1; }
if [[ $(id -u) -eq 0 ]]; then export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1; fi
mkdir -p "$out"
cd "$out"
rm -f cavity_*.h5
echo "cavity: Re $re, $n x $n cells, $t_end s, $np rank(s), output in $out"
mpirun -np "$np" "$movbed" -in "$here/in.cavity" -var Re "$re" -var N "$n" -var T "$t_end" \
  -var out cavity -echo none -log log.liggghts | grep -E --line-buffered "^fluid step|^fix movbed|ERROR"
last=$(ls cavity_*.h5 | tail -1)
/usr/bin/python3 "$root/tools/cavity_centerlines.py" "$last" "$re" --plot
echo "wrote $out/centerline_u.csv, centerline_v.csv, centerlines.png, cavity.xdmf (ParaView)"
