# shellcheck shell=bash
# Shared by bench/dem_vs_stock/run.sh, integrator.sh and sleep.sh (sourced after `here` is set):
# the project root, the work folder (the script's first argument, default
# build/bench/dem_vs_stock), the movbed executable (MOVBED, default build/bin/movbed; a relative
# path made absolute, since the runs cd into their folders), MPI allowed as root, and one OpenMP
# thread unless a run asks for more. need_bed: stop unless run.sh has packed bed.restart.
# steady_host: whether the host is steady enough to time on (below).
root=$(cd "$here/../.." && pwd)
work=${1:-$root/build/bench/dem_vs_stock}
[[ "$work" != /* ]] && work=$PWD/$work  # the scripts cd into it and read it from there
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
# work folder, which must hold in.time and bed.restart). The host is busy now where the slowest
# is more than report.py's BUSY_SPREAD above the fastest (the report would mark the scenes not
# reliable), or where even the fastest is more than BUSY_SPREAD above the fastest this
# executable has taken on this bed (kept in steady_best.txt; a host can be steadily slow while
# another guest loads it, and then spoils the runs after the check). Says which, and with
# WAIT_STEADY=M tries again every minute for up to M minutes (default 0: goes on at once). The
# bench then goes on either way, or with IF_STEADY=1 stops (exit status 3) where the host is still
# busy: a caller that retries later gets only runs timed on a steady host.
steady_host() {
  local limit=${WAIT_STEADY:-0} start=$SECONDS busy times verdict fastest key best=""
  busy=$(cd "$here" && /usr/bin/python3 -c "import report; print(report.BUSY_SPREAD)")
  key="$(sha1sum < "$movbed" | cut -c1-12) $(cat "$work/bed.stamp" 2>/dev/null)"
  [[ -f "$work/steady_best.txt" ]] && best=$(awk -v k="$key" '$1 " " $2 == k {print $3}' \
    "$work/steady_best.txt")
  while true; do
    times=()
    for _ in 1 2 3; do
      if ! (cd "$work" && "$movbed" -in in.time -var restart bed.restart \
        -var clumpfix multisphere/pgs -var pairstyle none -var options "history liggghts" \
        -var nsteps 400 -var tag steady -log log.steady > /dev/null); then
        echo "$script: the steadiness check's run failed ($work/log.steady); timing anyway"
        return 0
      fi
      times+=("$(awk '/^Loop time/ {print $4}' "$work/log.steady")")
    done
    # slowest over fastest, and fastest over the best before, against BUSY_SPREAD (unrounded,
    # as report.py takes it); prints the verdict, then the fastest
    verdict=$(printf '%s\n' "${times[@]}" | awk -v busy="$busy" -v best="${best:-0}" '
      NR == 1 {lo = hi = $1} {if ($1 < lo) lo = $1; if ($1 > hi) hi = $1}
      END {
        pct = 100 * busy
        if (hi / lo - 1 > busy)
          printf "busy: they spread by %.0f %%, more than the %.0f %% at which the report marks " \
                 "a scene not reliable", 100 * (hi / lo - 1), pct
        else if (best > 0 && lo / best - 1 > busy)
          printf "busy: steady (+%.0f %%), but the fastest is %.0f %% slower than the %s s this " \
                 "executable has taken here (steady_best.txt)", 100 * (hi / lo - 1),
                 100 * (lo / best - 1), best
        else
          printf "steady: +%.0f %%", 100 * (hi / lo - 1)
        printf "\n%s\n", lo
      }')
    fastest=${verdict##*$'\n'}
    verdict=${verdict%$'\n'*}
    if [[ -z "$best" ]] || awk -v a="$fastest" -v b="$best" 'BEGIN {exit !(a < b)}'; then
      best=$fastest
      { [[ -f "$work/steady_best.txt" ]] && awk -v k="$key" '$1 " " $2 != k' "$work/steady_best.txt"
        echo "$key $best"; } > "$work/steady_best.txt.new"
      mv "$work/steady_best.txt.new" "$work/steady_best.txt"
    fi
    echo "$script: the host is $verdict (the same 400 serial steps took ${times[*]} s)"
    [[ $verdict == steady* ]] && return 0
    if ((SECONDS - start + 60 > 60 * limit)); then
      if [[ ${IF_STEADY:-0} == 1 ]]; then
        echo "$script: still busy after $(((SECONDS - start) / 60)) min (WAIT_STEADY=$limit);" \
          "not timing (IF_STEADY=1): exit status 3"
        exit 3
      fi
      ((limit > 0)) && echo "$script: still busy after $(((SECONDS - start) / 60)) min" \
        "(WAIT_STEADY=$limit); timing anyway"
      ((limit == 0)) && echo "$script: timing anyway (WAIT_STEADY=M waits up to M minutes for a" \
        "steady host)"
      return 0
    fi
    sleep 60
  done
}
