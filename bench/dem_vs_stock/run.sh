#!/usr/bin/env bash
# bench/dem_vs_stock: movbed's fix multisphere/pgs against stock LIGGGHTS fix multisphere +
# pair gran on the same two scenes, side by side in one command.
#   1. pack a bed of about 5,000 clumps (20 templates, in.templates: 4 shapes x 40-120 mm,
#      5-12 spheres) with LIGGGHTS insertion, serially with stock contacts, settle it, write
#      bed.restart (in.pack); insert a falling cloud of about 900 clumps above it and write
#      rain.restart (in.rain). Both are kept and reused while their inputs are unchanged;
#   2. on each scene ("bed": the settled bed; "rain": the cloud landing on it, contacts
#      starting and ending every few steps), time the same NSTEPS steps with stock (1 and 2 MPI
#      ranks) and with multisphere/pgs (1 and 2 ranks, 2 OpenMP threads, both history modes,
#      with stock's clump integrator: what movbed's integrator gains, with sort 0 at 1
#      and 2 threads: what the clump order gains, with ghost_update all at 2 ranks: what
#      the restricted ghost update gains, at 2 ranks with Open MPI's own copy between the
#      ranks (CMA): what the launcher's copy through shared memory gains, and pinned to each
#      core alone and two at the same time: what the host's cores give, alone and sharing its
#      caches and memory), REPEATS times, stock and movbed alternating so that the machine's
#      drift falls on both;
#   3. print the tables (speed with its spread, ns per sphere-step, bulk results side by side,
#      what bounds 2 threads and 2 ranks, the cost of moving data between the cores before and
#      after, and before each repeat of a scene: cross_core.cpp) and write docs/benchmarks/dem.md.
# Usage: bench/dem_vs_stock/run.sh [work-folder]   (default build/bench/dem_vs_stock)
# Environment: NSTEPS (default 2000), REPEATS (default 2), SCENES (default "bed rain"), SETTLE_TIME
# (default 1.0 s), MOVBED, PROFILE=1 (adds a perf profile of the serial multisphere/pgs run on each
# scene to the report), WAIT_STEADY=M (before timing, wait up to M minutes for a steady host:
# common.sh, steady_host); with IF_STEADY=1 it stops, exit status 3, where the host is still busy.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
source "$here/common.sh"
nsteps=${NSTEPS:-2000}
repeats=${REPEATS:-2}
scenes=${SCENES:-bed rain}
settle=${SETTLE_TIME:-1.0}

mkdir -p "$work"
cp "$here"/in.pack "$here"/in.rain "$here"/in.rain_cloud "$here"/in.no_insert "$here"/in.templates "$here"/in.time "$here"/in.pair_* "$work/"
cp -r "$root/cases/packing/data" "$work/"
cd "$work"
stamp="$(cat in.pack in.templates | sha1sum | cut -c1-12)-$settle"
if [[ ! -f bed.restart || "$(cat bed.stamp 2>/dev/null)" != "$stamp" ]]; then
  echo "packing the bed (stock, 1 rank, ${settle} s of settling; a few minutes) ..."
  "$movbed" -in in.pack -var settle_time "$settle" -log log.pack | grep -E "^ +[0-9]+ |inserted"
  echo "$stamp" > bed.stamp
  rm -f rain.restart
fi
rain_stamp="$(cat bed.stamp in.rain in.rain_cloud in.templates | sha1sum | cut -c1-12)"
if [[ ! -f rain.restart || "$(cat rain.stamp 2>/dev/null)" != "$rain_stamp" ]]; then
  echo "inserting the falling cloud above the bed (stock, 1 step) ..."
  "$movbed" -in in.rain -log log.rain > /dev/null
  echo "$rain_stamp" > rain.stamp
fi

steady_host

# What moving cache lines between the two cores costs at the time (cross_core.cpp): the host
# places the virtual cores differently over time, and threads that share arrays depend on it.
cross_core() {
  if [[ -x ./cross_core && $(getconf _NPROCESSORS_ONLN) -ge 2 ]]; then
    ./cross_core 0 1 > "cross_core_$1.txt" 2>&1 || true
  fi
}
"${CXX:-c++}" -O2 -pthread -o cross_core "$here/cross_core.cpp" 2> /dev/null || rm -f cross_core
rm -f cross_core_*.txt
cross_core start

# name ranks clumpfix pairstyle options [core] (stock and movbed alternate; the serial
# multisphere/pgs run is followed at once by its 2-thread and 2-rank runs, the peers of the
# target ratios, so that the host changes little between them). The last two
# pin the serial multisphere/pgs run to one core each (taskset): on a shared virtual machine
# the cores are not always equally fast, and a run split evenly over two waits for the slower.
runs=(
  "stock          1 multisphere     gran -"
  "pgs            1 multisphere/pgs none history_liggghts"
  "pgs_threads2   1 multisphere/pgs none history_liggghts_threads_2"
  "pgs_np2        2 multisphere/pgs none history_liggghts"
  "stock_np2      2 multisphere     gran -"
  "pgs_reset      1 multisphere/pgs none -"
  "pgs_stockint   1 multisphere/pgs none history_liggghts_integrator_stock"
  "pgs_nosort     1 multisphere/pgs none history_liggghts_sort_0"
  "pgs_threads2_nosort 1 multisphere/pgs none history_liggghts_threads_2_sort_0"
  "pgs_np2_allghosts 2 multisphere/pgs none history_liggghts_ghost__update_all"
  "pgs_np2_cma    2 multisphere/pgs none history_liggghts"
  "pgs_moved      1 multisphere/pgs none history_liggghts_search_moved"
  "pgs_moved_np2  2 multisphere/pgs none history_liggghts_search_moved"
  "pgs_moved_threads2 1 multisphere/pgs none history_liggghts_search_moved_threads_2"
)
both_cores=0
if command -v taskset > /dev/null && [[ $(getconf _NPROCESSORS_ONLN) -ge 2 ]]; then
  both_cores=1
  runs+=("pgs_core0      1 multisphere/pgs none history_liggghts 0"
         "pgs_core1      1 multisphere/pgs none history_liggghts 1")
fi
# time_run SCENE REPEAT NAME NP FIX PAIRSTYLE OPTIONS [CORE]: one timed run, log.SCENE_NAME_REPEAT
time_run() {
  local scene=$1 rep=$2 name=$3 np=$4 fix=$5 pair=$6 options=$7 core=${8:-}
  options=${options//__/@}  # "__": an underscore in a keyword; "_": a space
  options=${options//_/ }
  options=${options//@/_}
  local pin=()
  [[ -n "$core" ]] && pin=(taskset -c "$core")
  # *_cma: Open MPI's messages between the ranks copied by the kernel from one process into
  # the other (CMA, a system call per message: Open MPI's default, which the movbed launcher
  # replaces by a copy through shared memory where the kernel isolates page tables:
  # choose_node_copy in coupler/src/launcher.cpp): what that choice gains
  local mpi=()
  [[ "$name" == *_cma ]] && mpi=(--mca btl_vader_single_copy_mechanism cma)
  [[ "$options" == "-" ]] && options=""
  local tag="${scene}_${name}_${rep}"
  local extra=""  # multisphere/pgs: candidate, touching and tested pairs in the thermo output
  [[ "$fix" == multisphere/pgs ]] && extra="f_clumps[2] f_clumps[3] f_clumps[7]"
  echo "$scene, repeat $rep: timing $name ($np rank(s), fix $fix $options${core:+, core $core}) ..."
  "${pin[@]}" mpirun --bind-to none "${mpi[@]}" -np "$np" "$movbed" -in in.time \
    -var restart "$scene.restart" -var clumpfix "$fix" -var pairstyle "$pair" \
    -var options "$options" -var nsteps "$nsteps" -var tag "$tag" -var extra "$extra" \
    -log "log.$tag" > /dev/null
}
for scene in $scenes; do
  for ((rep = 1; rep <= repeats; rep++)); do
    cross_core "${scene}_$rep"
    for run in "${runs[@]}"; do
      time_run "$scene" "$rep" $run
    done
    if [[ $both_cores == 1 ]]; then
      # two serial runs at the same time, one per core: what the shared caches and memory give
      pids=()
      for core in 0 1; do
        time_run "$scene" "$rep" "pgs_pair$core" 1 multisphere/pgs none history_liggghts "$core" &
        pids+=($!)
      done
      for pid in "${pids[@]}"; do wait "$pid"; done
    fi
  done
  if [[ "${PROFILE:-0}" == 1 ]] && command -v perf > /dev/null; then
    perf record -o "perf.$scene.data" -- "$movbed" -in in.time -var restart "$scene.restart" \
      -var clumpfix multisphere/pgs -var pairstyle none -var options "history liggghts" \
      -var nsteps "$nsteps" -var tag "${scene}_profile" -log "log.${scene}_profile" \
      > /dev/null 2>&1 || true
    perf report -i "perf.$scene.data" --no-children --sort dso,symbol 2> /dev/null \
      | grep -E "^ +[0-9]" | sed -E "s/[ -]+$//" | cut -c1-150 | head -15 \
      > "profile_$scene.txt" || true
  fi
done
cross_core end
/usr/bin/python3 "$here/report.py" --workdir . --nsteps "$nsteps" --repeats "$repeats" \
  --scenes $scenes --out "$root/docs/benchmarks/dem.md" --tools "$root/tools"
