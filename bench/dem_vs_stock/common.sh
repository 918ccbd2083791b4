# shellcheck shell=bash
# Shared by bench/dem_vs_stock/run.sh, integrator.sh and sleep.sh (sourced after `here` is set):
# the project root, the work folder (the script's first argument, default
# build/bench/dem_vs_stock), the movbed executable (MOVBED, default build/bin/movbed; a relative
# path made absolute, since the runs cd into their folders), MPI allowed as root, and one OpenMP
# thread unless a run asks for more. need_bed: stop unless run.sh has packed bed.restart.
# steady_host: whether the host is steady enough to time on (below).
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

# steady_host: times the serial multisphere/pgs run of the bed three times (400 steps, in the
# work folder, which must hold in.time and bed.restart). Where the slowest is more than
# report.py's BUSY_SPREAD above the fastest, the host is busy now and the report would mark the
# scenes not reliable: says so, and with WAIT_STEADY=M tries again every minute for up to M
# minutes (default 0: goes on at once). The bench goes on either way.
steady_host() {
  local limit=${WAIT_STEADY:-0} waited=0 busy spread times
  busy=$(cd "$here" && /usr/bin/python3 -c "import report; print(round(100 * report.BUSY_SPREAD))")
  while true; do
    times=()
    for _ in 1 2 3; do
      (cd "$work" && "$movbed" -in in.time -var restart bed.restart -var clumpfix multisphere/pgs \
        -var pairstyle none -var options "history liggghts" -var nsteps 400 -var tag steady \
        -log log.steady > /dev/null)
      times+=("$(awk '/^Loop time/ {print $4}' "$work/log.steady")")
    done
    spread=$(printf '%s\n' "${times[@]}" |
      awk 'NR == 1 {lo = hi = $1} {if ($1 < lo) lo = $1; if ($1 > hi) hi = $1}
           END {printf "%.0f", 100 * (hi / lo - 1)}')
    if ((spread <= busy)); then
      echo "$script: the host is steady: the same 400 serial steps took ${times[*]} s (+$spread %)"
      return 0
    fi
    echo "$script: the host is busy: the same 400 serial steps took ${times[*]} s (+$spread %," \
      "more than the $busy % at which the report marks a scene not reliable)"
    if ((waited >= limit)); then
      ((limit > 0)) && echo "$script: still busy after $waited min (WAIT_STEADY=$limit); timing anyway"
      ((limit == 0)) && echo "$script: timing anyway (WAIT_STEADY=M waits up to M minutes for a steady host)"
      return 0
    fi
    sleep 60
    waited=$((waited + 1))
  done
}
