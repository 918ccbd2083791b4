#!/usr/bin/env bash
# bench/dem_vs_stock/sleep.sh: what sleeping clumps (fix multisphere/pgs keyword sleep yes) gain
# and what they change, against the full model (sleep no) in the same command, on four scenes:
#   settle   the bench bed of run.sh poured and settled from scratch (in.pack, SETTLE_TIME s);
#   bed      the settled bed (bed.restart): WARMUP steps (its clumps fall asleep), then NSTEPS
#            timed steps;
#   rain     the same warm-up, then the falling cloud of in.rain_cloud inserted above the bed,
#            which lands on it asleep: NSTEPS timed steps;
#   channel  the demo channel (cases/channel, recirculating, its bed packed once), T s of
#            coupled flow from the same bed and log-law start, at NP ranks.
# Each scene REPEATS times, sleep no and yes alternating. Prints the tables (loop times, the
# speed-up of every repeat with median and spread, clumps asleep, and the results of both side
# by side: bed height, solid fraction, kinetic energy; for the channel U/u*, depth and the
# per-size transport) and writes docs/benchmarks/dem_sleep.md.
# Usage: bench/dem_vs_stock/sleep.sh [work-folder]   (default build/bench/dem_vs_stock; run
# bench/dem_vs_stock/run.sh first: it packs bed.restart)
# Environment: NSTEPS (2000), WARMUP (2000), REPEATS (2), SETTLE_TIME (1.0), T (3), NP (2), SCENES
# (default "settle bed rain channel"), MOVBED, OPTIONS (the sleep keywords, default "sleep yes"),
# WAIT_STEADY=M (before timing, wait up to M minutes for a steady host: common.sh, steady_host);
# with IF_STEADY=1 it stops, exit status 3, where the host is still busy.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
source "$here/common.sh"
nsteps=${NSTEPS:-2000}
warmup=${WARMUP:-2000}
repeats=${REPEATS:-2}
settle=${SETTLE_TIME:-1.0}
T=${T:-3}
np=${NP:-2}
scenes=${SCENES:-settle bed rain channel}
sleep_options=${OPTIONS:-sleep yes}
need_bed
cp "$here"/in.pack "$here"/in.rain_cloud "$here"/in.no_insert "$here"/in.templates "$here"/in.time \
  "$here"/in.pair_* "$work/"
cd "$work"
steady_host
mkdir -p sleep
variant_options() { [[ "$1" == yes ]] && echo "$sleep_options" || echo ""; }
for ((rep = 1; rep <= repeats; rep++)); do
  for scene in $scenes; do
    for s in no yes; do
      name=${scene}_sleep_${s}_$rep
      opts=$(variant_options "$s")
      echo "sleep.sh: $scene, sleep $s, repeat $rep"
      case "$scene" in
        settle)
          "$movbed" -in in.pack -var settle_time "$settle" -var clumpfix multisphere/pgs \
            -var pairstyle none -var options "$opts" -var tag "$name" -var outputs 1 \
            -var restart_to "bed_$name.restart" -log "sleep/log.$name" > /dev/null
          mv -f "spheres_$name.txt" "ke_$name.txt" sleep/
          rm -f "bed_$name.restart" ;;
        bed | rain)
          "$movbed" -in in.time -var clumpfix multisphere/pgs -var pairstyle none \
            -var options "$opts" -var warmup "$warmup" -var nsteps "$nsteps" \
            -var insert "$([[ $scene == rain ]] && echo in.rain_cloud || echo in.no_insert)" \
            -var tag "$name" \
            -var extra "f_clumps[8]" -log "sleep/log.$name" > /dev/null
          mv -f "spheres_$name.txt" "ke_$name.txt" sleep/ ;;
        channel)
          folder=$work/sleep/$name
          mkdir -p "$folder/post"
          first=$work/sleep/channel_sleep_no_1
          skip=0
          if [[ "$folder" != "$first" ]]; then
            cp "$first/bed.restart" "$folder/"
            cp "$first/post/settle_clumps.txt" "$folder/post/"
            skip=1
          fi
          MOVBED=$movbed NP=$np T=$T SKIP_SETUP=$skip CLUMP_OPTIONS="$opts" \
            "$root/cases/channel/run.sh" "$folder" > "$folder/run.log" 2>&1 ||
            { tail -20 "$folder/run.log"; exit 1; } ;;
        *) echo "sleep.sh: unknown scene '$scene' (allowed: settle bed rain channel)" >&2; exit 1 ;;
      esac
    done
  done
done
/usr/bin/python3 "$here/sleep_report.py" --workdir "$work/sleep" --repeats "$repeats" \
  --scenes $scenes --nsteps "$nsteps" --warmup "$warmup" --settle "$settle" --T "$T" --np "$np" \
  --options "$sleep_options" --report "$here/report.py" --tools "$root/tools" \
  --out "$root/docs/benchmarks/dem_sleep.md"
