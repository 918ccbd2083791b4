#!/usr/bin/env bash
# Benchmark of the particle-fluid coupling (issue 8), three parts:
#   1. ten Cate et al. (2002) settling sphere, speed against error: E4 at D/dx = 6, 8, 12, 16
#      and E1 at 6, 8, 12 (cases/settling_sphere/run.sh), peak velocity against the measured one,
#      wall time of each;
#   2. the coupling interval: E4 at D/dx = 6 with every = 5, 10, 20, 24 DEM steps;
#   3. what coupling costs: a gravel bed (about 470 clumps, 3,700 spheres) under a flow on
#      72,000 cells, coupled and fluid-only on the same grid and the same fluid steps, twice each,
#      alternating; per-interval cost of each part (solid fraction, covered faces, forcing, sphere
#      forces, DEM, fluid) and the ratios.
# Usage: MOVBED=build/bin/movbed NP=2 bench/coupled/run.sh [quick]
#   quick: E4 at 6 and 8 only, two intervals, one cost pair (a check of the script).
#   RESUME=1: settling runs that finished in an earlier call (their summary.txt is there) are
#   read back instead of run again (the cost runs are always timed afresh).
#   NOTE: a sentence on the conditions of the run, printed at the top of the report.
# Prints the tables and writes docs/benchmarks/coupled.md (report.py). Takes about two hours.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
movbed=${MOVBED:-$root/build/bin/movbed}
[[ "$movbed" == */* && "$movbed" != /* ]] && movbed=$PWD/$movbed  # runs cd into their folders
np=${NP:-2}
mode=${1:-full}
work=${WORK:-$root/build/bench/coupled}
[[ -x "$movbed" ]] || { echo "run.sh: no movbed at $movbed (scripts/build.sh first)" >&2; exit 1; }
if [[ $(id -u) -eq 0 ]]; then export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1; fi
mkdir -p "$work"
mkdir -p "$work/settling"
results="$work/results.txt"
: > "$results"

# 1 and 2: settling sphere (one line of summary.txt per run)
# NOTE: each run stops after the peak (E4 at 1.15 s, E1 at 2.6 s), before the sphere lands.
settle() {  # case n every(or "") tag
  local dir="$work/settling/$4"
  if [[ "${RESUME:-0}" == 1 && -s "$dir/summary.txt" && -s "$dir/log.liggghts" ]]; then
    echo "run.sh: settling $4 read back from $dir (RESUME=1)" >&2
  else
    settle_run "$@"
  fi
  cells=$(grep -m1 -oE "[0-9]+ x [0-9]+ x [0-9]+ cells" "$dir/log.liggghts")
  every=$(grep -m1 -oE "every [0-9]+ DEM steps" "$dir/log.liggghts" | grep -oE "[0-9]+")
  echo "settling $4 case=$1 n=$2 every=$every cells=\"$cells\" ranks=$np $(cat "$dir/summary.txt")" \
    | tee -a "$results"
}
settle_run() {  # case n every(or "") tag
  local dir="$work/settling/$4"
  rm -f "$dir/summary.txt"
  if [[ -n "$3" ]]; then export EVERY=$3; else unset EVERY; fi
  if [[ "$1" == E1 ]]; then export T=2.6; else export T=1.15; fi
  MOVBED="$movbed" NP="$np" "$root/cases/settling_sphere/run.sh" "$1" "$2" "$dir" > "$dir.log" 2>&1 \
    || { echo "run.sh: settling $1 $2 failed, see $dir.log" >&2; exit 1; }
}
if [[ "$mode" == quick ]]; then
  for n in 6 8; do settle E4 $n "" "E4_n$n"; done
  for e in 10 24; do settle E4 6 $e "E4_n6_every$e"; done
else
  for n in 6 8 12 16; do settle E4 $n "" "E4_n$n"; done
  for n in 6 8 12; do settle E1 $n "" "E1_n$n"; done
  for e in 5 10 20 24; do settle E4 6 $e "E4_n6_every$e"; done
fi
unset EVERY T

# 3: cost of the coupling
bed="$work/bed"
mkdir -p "$bed"
cp "$here"/in.bed_flow* "$here"/bed_*.in "$here"/*.multisphere "$bed"/
(cd "$bed" && "$movbed" -in in.bed_flow.setup -echo none -log log.setup > /dev/null)
pairs=2
[[ "$mode" == quick ]] && pairs=1
for k in $(seq "$pairs"); do
  for couple in yes no; do
    (cd "$bed" && mpirun -np 1 "$movbed" -in in.bed_flow -var couple $couple -echo none \
       -log log.$couple.$k > /dev/null)
    echo "cost couple=$couple round=$k $(grep -E "^Loop time|fix movbed/fluid: [0-9]+ fluid steps|fix movbed/fluid: coupling" "$bed/log.$couple.$k" | tr '\n' ' ') p-iter $(grep -oE "p-iter [0-9]+" "$bed/log.$couple.$k" | awk '{s+=$2; n++} END {printf "%.1f", s/n}')" \
      | tee -a "$results"
  done
done
/usr/bin/python3 "$here/report.py" "$results" --out "$root/docs/benchmarks/coupled.md" ${NOTE:+--note "$NOTE"}
