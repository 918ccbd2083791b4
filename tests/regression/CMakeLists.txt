# Regression tests of the launcher: stock tutorials against /usr/bin/liggghts, and the
# command-line behaviour (help, refused and unknown styles, bad keywords).

find_path(LIGGGHTS_TUTORIALS_DIR NAMES packing/in.packing
  PATHS /usr/share/doc/liggghts/examples/LIGGGHTS/Tutorials_public NO_DEFAULT_PATH)
if(NOT LIGGGHTS_TUTORIALS_DIR OR NOT LIGGGHTS_EXECUTABLE)
  message(FATAL_ERROR "movbed tests: the stock LIGGGHTS tutorials or /usr/bin/liggghts are "
                      "missing; install the Debian packages 'liggghts-doc' and 'liggghts'")
endif()

set(_compare ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/compare_thermo.py
    --liggghts ${LIGGGHTS_EXECUTABLE} --movbed $<TARGET_FILE:movbed>
    --mpiexec ${MPIEXEC_EXECUTABLE} --np @NP@)

# movbed_tutorial_test(<tutorial> <script> <scale> <thermo>): same thermo as stock at np1, np2.
function(movbed_tutorial_test tutorial script scale thermo)
  movbed_add_test(NAME launcher.tutorial.${tutorial} NP 1 2 LABELS quick
    DRIVER ${_compare} --tutorial ${LIGGGHTS_TUTORIALS_DIR}/${tutorial} --script ${script}
           --scale ${scale} --thermo ${thermo})
endfunction()

movbed_tutorial_test(multisphere_stone_restitution in.multisphere 0.5 1000)
# The same tutorial switched to fix multisphere/pgs as a user would (compare_thermo.py --pgs):
# identical thermo, including fix check/timestep/pgs in place of check/timestep/gran (issue 11).
movbed_add_test(NAME launcher.tutorial.multisphere_stone_restitution.pgs NP 1 2 LABELS quick
  DRIVER ${_compare} --tutorial ${LIGGGHTS_TUTORIALS_DIR}/multisphere_stone_restitution
         --script in.multisphere --scale 0.1 --thermo 1000 --min-rows 4 --pgs)
# Clumps and free spheres (in no clump, fix nve/sphere; more inserted during the run) under
# gravity between primitive walls:
# fix multisphere/pgs builds the walls' neighbour lists, computes their contacts and does
# gravity's pass on the free spheres itself (fix_multisphere_pgs_walls.cpp). Identical thermo
# to stock (gravity's energy of the free spheres, kinetic energy, a free sphere's height and
# speed) at 1 and 2 ranks and on 2 threads; sort 0 keeps the atoms in stock's order for the
# sums over atoms.
movbed_add_test(NAME styles.multisphere_pgs.free_spheres NP 1 2 LABELS quick
  DRIVER ${_compare} --tutorial ${CMAKE_CURRENT_SOURCE_DIR}/inputs --script in.free_spheres
         --thermo 500 --min-rows 12 --pgs --pgs-options "sort 0")
movbed_add_test(NAME styles.multisphere_pgs.free_spheres_threads2 NP 1 LABELS quick
  DRIVER ${_compare} --tutorial ${CMAKE_CURRENT_SOURCE_DIR}/inputs --script in.free_spheres
         --thermo 500 --min-rows 12 --pgs --pgs-options "sort 0 threads 2")
movbed_tutorial_test(packing in.packing 0.1 500)
movbed_tutorial_test(meshGran in.meshGran 0.4 1000)

set(_check ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_output.py)
set(_box "units si\\natom_style granular\\nregion r block 0 1 0 1 0 1 units box\\ncreate_box 1 r")

movbed_add_test(NAME launcher.help NP 1 LABELS quick
  DRIVER ${_check} --expect "Command line options" --expect "[*] Fix styles"
         --expect "[*] movbed styles" --expect "compute clump/local +per-clump"
         --expect "-comm liggghts +LIGGGHTS' own Comm"
         -- $<TARGET_FILE:movbed> -h)

movbed_add_test(NAME launcher.comm_switch NP 1 LABELS quick
  DRIVER ${_check} --rc nonzero
         --expect "movbed: command-line switch -comm must be 'paired' or 'liggghts' \\(found 'pairs'\\)"
         -- $<TARGET_FILE:movbed> -comm pairs -in in.none)

# Open MPI's copy of messages between the ranks of a node (choose_node_copy in
# coupler/src/launcher.cpp): through shared memory where the kernel isolates page tables (PTI),
# with a line in the log, unless the user has chosen (here: in the environment).
set(_meltdown "")
if(EXISTS /sys/devices/system/cpu/vulnerabilities/meltdown)
  file(READ /sys/devices/system/cpu/vulnerabilities/meltdown _meltdown)
endif()
set(_node_copy_line "movbed: Open MPI copies the messages between ranks on a node through shared")
if(_meltdown MATCHES "PTI")
  set(_node_copy --expect "${_node_copy_line} memory \\(btl_vader_single_copy_mechanism none\\)")
else()
  set(_node_copy --reject "${_node_copy_line}")
endif()
movbed_add_test(NAME launcher.node_copy NP 2 LABELS quick
  DRIVER ${_check} --input "in.box=${_box}" ${_node_copy}
         -- ${MPIEXEC_EXECUTABLE} -np @NP@ $<TARGET_FILE:movbed> -in in.box)
movbed_add_test(NAME launcher.node_copy_chosen NP 2 LABELS quick
  DRIVER ${_check} --input "in.box=${_box}" --reject "${_node_copy_line}"
         --expect "movbed: registered"
         -- env OMPI_MCA_btl_vader_single_copy_mechanism=cma
            ${MPIEXEC_EXECUTABLE} -np @NP@ $<TARGET_FILE:movbed> -in in.box)

movbed_add_test(NAME launcher.unknown_style NP 1 2 LABELS quick
  DRIVER ${_check} --rc nonzero
         --input "in.unknown=${_box}\\nfix 1 all multisphere/nonexistent"
         --expect "ERROR: Invalid fix style: \"multisphere/nonexistent\""
         -- ${MPIEXEC_EXECUTABLE} -np @NP@ $<TARGET_FILE:movbed> -in in.unknown)

movbed_add_test(NAME launcher.refuses_stock_name NP 1 2 LABELS quick
  DRIVER ${_check} --rc 1
         --input "in.any=${_box}"
         --expect "ERROR: movbed: fix style 'gravity' already exists in LIGGGHTS"
         --reject "Created orthogonal box"
         -- ${MPIEXEC_EXECUTABLE} -np @NP@ $<TARGET_FILE:movbed_with_conflict> -in in.any)

# LIGGGHTS' clear builds a new Modify and Comm: the launcher registers its styles (and puts its
# paired Comm) again, so a script that runs a fix multisphere/pgs scene, clears and runs it
# again prints the same last thermo line twice (inputs/in.clear).
movbed_add_test(NAME launcher.clear NP 1 2 LABELS quick
  DRIVER ${_check} --copy ${CMAKE_CURRENT_SOURCE_DIR}/inputs --reject "ERROR"
         --expect "(?s)\\n( +6000 +360 +[0-9][-+0-9.e]*) *\\n.*movbed: after clear, registered 4 styles again .*\\n\\1 *\\n"
         --expect "-comm paired: the paired Comm again"
         -- ${MPIEXEC_EXECUTABLE} -np @NP@ $<TARGET_FILE:movbed> -in in.clear -log none)

movbed_add_test(NAME styles.compute_clump_local.bad_keyword NP 1 LABELS quick
  DRIVER ${_check} --rc nonzero
         --input "in.bad=${_box}\\ncompute c all clump/local xcm bogus"
         --expect "unknown keyword 'bogus' \\(allowed: id type nspheres mass xcm"
         -- $<TARGET_FILE:movbed> -in in.bad)

movbed_add_test(NAME styles.compute_clump_local.needs_fix NP 1 LABELS quick
  DRIVER ${_check} --rc nonzero
         --input "in.nofix=${_box}\\ncompute c all clump/local\\nrun 1"
         --expect "compute clump/local needs a fix multisphere or multisphere/pgs"
         -- $<TARGET_FILE:movbed> -in in.nofix)

# ---- fix multisphere/pgs against stock fix multisphere (tests/regression/inputs/in.*) ----
# Each test sets a scene up once with stock fix multisphere at 1 rank (parallel insertion
# differs by rank), then runs it with stock (pair gran) and with multisphere/pgs at 1 and 2
# ranks and 2 OpenMP threads, and compares per clump (compare_clumps.py). Oracles: stock
# LIGGGHTS (history liggghts must reproduce it), the 1-rank run (2 ranks, 2 threads), closed
# forms (restitution, energy and angular momentum of free rotation).
set(_clumps ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/compare_clumps.py
    --movbed $<TARGET_FILE:movbed> --mpiexec ${MPIEXEC_EXECUTABLE}
    --inputs ${CMAKE_CURRENT_SOURCE_DIR}/inputs)
set(_stock "clumpfix=multisphere,pairstyle=gran")
set(_pgs_l "clumpfix=multisphere/pgs,options=history liggghts")

# movbed_clump_test(<scene> LABELS ... ARGS ...): one driver run using up to 2 ranks.
function(movbed_clump_test scene)
  cmake_parse_arguments(C "" "" "LABELS;ARGS" ${ARGN})
  movbed_add_test(NAME styles.multisphere_pgs.${scene} NP 2 LABELS ${C_LABELS}
    DRIVER ${_clumps} --script in.${scene} ${C_ARGS})
endfunction()

foreach(scene drop collide)
  movbed_clump_test(${scene} LABELS quick ARGS
    --case "setup:1:script=in.${scene}.setup,pairstyle=gran"
    --case "stock:1:${_stock}" --case "pgs:1:${_pgs_l}" --case "pgs_np2:2:${_pgs_l}"
    --case "pgs_threads2:1:${_pgs_l} threads 2"
    --agree "pgs=stock:1e-10" --agree "pgs_np2=pgs:1e-10" --agree "pgs_threads2=pgs:1e-10"
    --expect "pgs_np2:seconds per stage \\(largest over ranks / mean\\): integrate [0-9]")
endforeach()

# The drop onto an STL mesh ramp (fix mesh/surface + fix wall/gran mesh) instead of a primitive.
movbed_add_test(NAME styles.multisphere_pgs.drop_mesh NP 2 LABELS quick
  DRIVER ${_clumps} --script in.drop
    --case "setup:1:script=in.drop.setup,pairstyle=gran"
    --case "stock:1:${_stock},floor=mesh" --case "pgs:1:${_pgs_l},floor=mesh"
    --case "pgs_np2:2:${_pgs_l},floor=mesh" --case "pgs_threads2:1:${_pgs_l} threads 2,floor=mesh"
    --agree "pgs=stock:1e-10" --agree "pgs_np2=pgs:1e-10" --agree "pgs_threads2=pgs:1e-10")

# 500 clumps colliding from the first step: per clump over the first 200 steps. Keyword sort
# (the clump order, by default at the set-up and every 1000 steps) also every 20 steps, and off.
# The walls' contacts, on the fix's threads and (Hertz with tangential history) by movbed's wall
# kernel, give LIGGGHTS' own bits (pgs_walls_liggghts: with store_force yes, which changes no
# force, the walls stay LIGGGHTS' and their model's).
movbed_clump_test(bed LABELS quick ARGS
  --case "setup:1:script=in.bed.setup,pairstyle=gran"
  --case "stock:1:${_stock}" --case "pgs:1:${_pgs_l}" --case "pgs_np2:2:${_pgs_l}"
  --case "pgs_threads2:1:${_pgs_l} threads 2" --case "reset:1:clumpfix=multisphere/pgs"
  --case "reset_np2:2:clumpfix=multisphere/pgs"
  --case "pgs_stockint:1:${_pgs_l} integrator stock"
  --case "pgs_stockint_np2:2:${_pgs_l} integrator stock"
  --case "pgs_stockint_threads2:1:${_pgs_l} threads 2 integrator stock"
  --case "pgs_sort20:1:${_pgs_l} sort 20" --case "pgs_sort20_np2:2:${_pgs_l} sort 20"
  --case "pgs_sort20_threads2:1:${_pgs_l} sort 20 threads 2" --case "pgs_nosort:1:${_pgs_l} sort 0"
  --case "pgs_walls_liggghts:1:${_pgs_l},walls=store_force yes"
  --case "pgs_np2_liggghts_comm:2:${_pgs_l},switches=-comm liggghts"
  --case "pgs_np2_all_ghosts:2:${_pgs_l} ghost_update all,extra=f_clumps[2]"
  --case "pgs_np2_candidates:2:${_pgs_l},extra=f_clumps[2]"
  --case "pgs_np2_restarts:2:${_pgs_l},restart_every=30"
  --case "pgs_np2_restarts_liggghts_comm:2:${_pgs_l},restart_every=30,switches=-comm liggghts"
  --agree "pgs=stock:1e-10" --agree "pgs_np2=pgs:1e-10" --agree "pgs_threads2=pgs:1e-10"
  --agree "reset_np2=reset:1e-10"
  --agree "pgs=pgs_stockint:0" --agree "pgs_np2=pgs_stockint_np2:0"
  --agree "pgs_threads2=pgs_stockint_threads2:0"
  --agree "pgs_sort20=stock:1e-10" --agree "pgs_sort20_np2=pgs_sort20:1e-10"
  --agree "pgs_sort20_threads2=pgs_sort20:0" --agree "pgs_nosort=stock:1e-10"
  --same "pgs=stock:^(Neighbor list builds|Dangerous builds) = ([0-9]+)"
  --same "pgs_np2=stock:^(Neighbor list builds|Dangerous builds) = ([0-9]+)"
  --same "pgs_threads2=stock:^(Neighbor list builds|Dangerous builds) = ([0-9]+)"
  --expect "pgs_threads2:seconds per stage.*skin check [0-9]"
  --agree "pgs=pgs_walls_liggghts:0" --agree "pgs_threads2=pgs_walls_liggghts:0"
  --expect "pgs:fix wall/gran xw1 xw2 yw1 yw2 zw1: touching contacts by movbed's Hertz wall kernel"
  --expect "pgs_threads2:fix wall/gran xw1 xw2 yw1 yw2 zw1: touching contacts by movbed's Hertz"
  --reject "pgs_walls_liggghts:by movbed's Hertz wall kernel"
  --agree "pgs_np2=pgs_np2_liggghts_comm:0" --agree "pgs_np2=pgs_np2_all_ghosts:1e-10"
  --same "pgs_np2_candidates=pgs_np2_all_ghosts:^ +([0-9]+) +[0-9]+ +\\S+ +([0-9]+) *$"
  --agree "pgs_np2_restarts=pgs_np2_restarts_liggghts_comm:0"
  --expect "pgs_np2:ghost update of every step: only the ghosts of contact candidates"
  --expect "pgs_np2:ghosts per rank \\(mean over the rebuilds and ranks\\): [0-9]+, of them [0-9]+ within reach of a contact \\(searched and gathered\\) and [0-9]+ kept current"
  --expect "pgs_np2_all_ghosts:every ghost, as LIGGGHTS does \\(keyword ghost_update all"
  --expect "pgs_np2_liggghts_comm:every ghost, as LIGGGHTS does \\(LIGGGHTS' own Comm"
  --reject "pgs:ghost update|ghosts per rank"
  --expect "pgs_threads2:fix wall/gran xw1 xw2 yw1 yw2 zw1: contacts and neighbour lists on 2 threads"
  --expect "pgs_threads2:fix gravity gravi: on the atoms in no clump only"
  --reject "pgs_walls_liggghts:fix wall/gran .*: contacts and neighbour lists on")

# The same scene with periodic side boundaries (clumps touch across them, and have ghost images
# on their own rank) on 1, 2 and 4 ranks (2 x 2: ghosts of the corner neighbour come through
# a second swap): movbed's clump exchanges between ranks (flagged ghosts only) give exactly
# what stock's exchanges give (integrator stock), and stock's trajectories to 1e-10. At 4
# ranks the oracle is stock at 4 ranks: there stock's own per-sphere velocities at two of the
# printed steps differ from its 1-rank run (sphere energies 3.5e-7, clumps 1e-16), and
# multisphere/pgs reproduces that to the bit. The launcher's paired ghost swaps give what
# LIGGGHTS' own Comm gives (-comm liggghts) to the bit at 2 x 2 ranks, and at 4 x 1 with a ghost
# cutoff (0.1 m) beyond the next rank's 0.075 m, so that x has two pairs of swaps. The
# neighbour lists are built at the same steps as stock's at 1, 2 and 4 ranks (at 4 ranks an
# owned sphere whose clump was on another rank may hold a position placed a step before, as in
# stock, and LIGGGHTS' skin check counts that move).
set(_np4_flags "")  # 4 ranks on fewer cores (Open MPI's mpiexec), as movbed_mpiexec_command does
if(MOVBED_HOST_CORES LESS 4 AND MPIEXEC_EXECUTABLE MATCHES "mpiexec|mpirun")
  set(_np4_flags --mpiexec-flags=--oversubscribe)
endif()
movbed_add_test(NAME styles.multisphere_pgs.bed_periodic NP 2 LABELS quick
  DRIVER ${_clumps} --script in.bed ${_np4_flags}
  --case "setup:1:script=in.bed.setup,pairstyle=gran,boundary=p p f"
  --case "stock:1:${_stock}" --case "pgs:1:${_pgs_l}" --case "pgs_np2:2:${_pgs_l}"
  --case "pgs_stockint_np2:2:${_pgs_l} integrator stock"
  --case "stock_np4:4:${_stock},procs=2 2 1" --case "pgs_np4:4:${_pgs_l},procs=2 2 1"
  --case "pgs_stockint_np4:4:${_pgs_l} integrator stock,procs=2 2 1"
  --case "pgs_np4_liggghts_comm:4:${_pgs_l},procs=2 2 1,switches=-comm liggghts"
  --case "pgs_np4x:4:${_pgs_l},procs=4 1 1,ghostcut=0.1"
  --case "pgs_np4x_liggghts_comm:4:${_pgs_l},procs=4 1 1,ghostcut=0.1,switches=-comm liggghts"
  --case "pgs_threads2:1:${_pgs_l} threads 2"
  --case "pgs_all_ghosts:1:${_pgs_l} ghost_update all,extra=f_clumps[2]"
  --case "pgs_candidates:1:${_pgs_l},extra=f_clumps[2]"
  --agree "pgs=stock:1e-10" --agree "pgs_np2=pgs:1e-10" --agree "pgs_np4=stock_np4:1e-10"
  --agree "pgs=pgs_all_ghosts:1e-10"
  --same "pgs_candidates=pgs_all_ghosts:^ +([0-9]+) +[0-9]+ +\\S+ +([0-9]+) *$"
  --expect "pgs:ghosts per rank \\(mean over the rebuilds and ranks\\): [0-9]+, of them [0-9]+ within reach of a contact \\(searched and gathered\\) and [0-9]+ kept current"
  --agree "pgs_threads2=pgs:1e-10"
  --agree "pgs_np2=pgs_stockint_np2:0" --agree "pgs_np4=pgs_stockint_np4:0"
  --agree "pgs_np4=pgs_np4_liggghts_comm:0" --agree "pgs_np4x=pgs_np4x_liggghts_comm:0"
  --same "pgs=stock:^(Neighbor list builds|Dangerous builds) = ([0-9]+)"
  --same "pgs_np2=stock:^(Neighbor list builds|Dangerous builds) = ([0-9]+)"
  --same "pgs_np4=stock_np4:^(Neighbor list builds|Dangerous builds) = ([0-9]+)")

# Sleeping clumps (keyword sleep yes): the 500 clumps of in.bed.setup settle for 1.5 s (nearly
# all of them fall asleep), then 40 more are poured onto the sleeping bed, whose impacts must
# wake it (in.sleep). Checks: threads give the serial run's trajectories to the bit (also
# without sleep, where the settled clumps in the box's edges touch two walls: the walls'
# contacts on the fix's threads against LIGGGHTS' own, pgs_walls_liggghts); the bed's
# bulk measures (mean clump height, solid fraction, mean kinetic energy) at 1 and 2 ranks agree
# with the run without sleep within 3 %, the spread of equivalent realizations of such a bed
# (measured for bed_settled below: up to 3.0 % in mean clump height); the end-of-run lines show
# at least half the clumps asleep before the pour and at least 100 woken by it. The settling
# was 1 s until 2026-12-23: then how many slept depended on the realization, still creeping
# there (runs that differ only at round-off, in the order in which pair forces are added, gave
# 353, 499 and 246 of 500 at 1 rank); after 1.5 s the 246 realization has 499 asleep. The
# candidate search only from the spheres that moved (the default) gives the bits of a full
# search at every rebuild (search full), at 1 and 2 ranks (there the atoms of a rebuild are
# matched to those of the last full search by tag: migrations and new ghosts). With periodic
# side boundaries at 2 ranks (sleep_periodic) sleeping clumps lie across the boundary between
# the ranks, and ghosts are periodic images (tags with several images).
set(_pgs_sleep "clumpfix=multisphere/pgs,options=sleep yes")
movbed_add_test(NAME styles.multisphere_pgs.sleep NP 2 LABELS quick
  DRIVER ${_clumps} --script in.sleep
    --case "setup:1:script=in.bed.setup,pairstyle=gran"
    --case "pgs:1:clumpfix=multisphere/pgs" --case "sleep:1:${_pgs_sleep}"
    --case "sleep_threads2:1:${_pgs_sleep} threads 2" --case "sleep_np2:2:${_pgs_sleep}"
    --case "pgs_searchfull:1:clumpfix=multisphere/pgs,options=search full"
    --case "pgs_np2:2:clumpfix=multisphere/pgs"
    --case "pgs_searchfull_np2:2:clumpfix=multisphere/pgs,options=search full"
    --case "pgs_threads2:1:clumpfix=multisphere/pgs,options=threads 2"
    --case "pgs_walls_liggghts:1:clumpfix=multisphere/pgs,walls=store_force yes"
    --agree "sleep_threads2=sleep:0" --bulk "sleep=pgs:0.03" --bulk "sleep_np2=pgs:0.03"
    --agree "pgs_searchfull=pgs:0" --agree "pgs_searchfull_np2=pgs_np2:0"
    --agree "pgs=pgs_walls_liggghts:0" --agree "pgs_threads2=pgs_walls_liggghts:0"
    --reject "pgs_walls_liggghts:fix wall/gran .*: contacts and neighbour lists on"
    --expect "sleep:sleep: (2[5-9][0-9]|[34][0-9][0-9]|500) of 500 clumps asleep at the end of the run"
    --expect "sleep:sleep: [0-9]+ of 540 clumps asleep at the end of the run. [0-9]+ put to sleep and [1-9][0-9][0-9]+ woken"
    --expect "sleep_np2:sleep: (2[5-9][0-9]|[34][0-9][0-9]|500) of 500 clumps asleep")
movbed_add_test(NAME styles.multisphere_pgs.sleep_periodic NP 2 LABELS quick
  DRIVER ${_clumps} --script in.sleep
    --case "setup:1:script=in.bed.setup,pairstyle=gran,boundary=p p f"
    --case "pgs:1:clumpfix=multisphere/pgs" --case "sleep_np2:2:${_pgs_sleep}"
    --case "pgs_np2:2:clumpfix=multisphere/pgs"
    --case "pgs_searchfull_np2:2:clumpfix=multisphere/pgs,options=search full"
    --bulk "sleep_np2=pgs:0.03" --agree "pgs_searchfull_np2=pgs_np2:0"
    --expect "sleep_np2:sleep: (2[5-9][0-9]|[34][0-9][0-9]|500) of 500 clumps asleep")

# Settled bed (1500 clumps, 1 s, about 5 min): bulk measures of movbed (history liggghts)
# against stock to 1 % (issue 3). Runs at 2 ranks, and history reset (a different contact
# model), are printed, not checked: 1 and 2 ranks start to differ at round-off (1e-15) and
# the pour amplifies it chaotically, so they are different realizations of the bed, and in this
# two-layer bed one pair of realizations differs by up to 3 % in mean clump height (measured:
# stock vs stock at 2 ranks 1.3 %, history reset 1 vs 2 ranks 3.0 %). Rank and thread
# independence are checked per clump before the divergence instead (scenes drop, collide,
# bed, cross).
movbed_add_test(NAME styles.multisphere_pgs.bed_settled NP 2 LABELS long TIMEOUT 3600
  DRIVER ${_clumps} --script in.bed
    --case "setup:1:script=in.bed.setup,pairstyle=gran,nclumps=1500,side=0.5"
    --case "stock:1:${_stock},nsteps=20000,side=0.5"
    --case "stock_np2:2:${_stock},nsteps=20000,side=0.5"
    --case "pgs:1:${_pgs_l},nsteps=20000,side=0.5"
    --case "reset:1:clumpfix=multisphere/pgs,nsteps=20000,side=0.5"
    --case "reset_np2:2:clumpfix=multisphere/pgs,nsteps=20000,side=0.5"
    --bulk "pgs=stock:0.01"
    --report "stock_np2=stock" --report "reset_np2=reset" --report "reset=stock")

# A lasting clump-clump contact migrates between ranks; restarts written at 2 ranks continue
# at 1 rank exactly as stock's do (contact history included), also from a stock restart.
movbed_clump_test(cross LABELS quick ARGS
  --case "setup:1:script=in.cross.setup,pairstyle=gran"
  --case "stock:1:${_stock}" --case "pgs:1:${_pgs_l}" --case "pgs_np2:2:${_pgs_l}"
  --case "reset:1:clumpfix=multisphere/pgs" --case "reset_np2:2:clumpfix=multisphere/pgs"
  --case "stock_half:2:${_stock},nsteps=2500,restart_to=stock_half.restart"
  --case "stock_rest:1:${_stock},nsteps=2500,restart_from=stock_half.restart"
  --case "pgs_half:2:${_pgs_l},nsteps=2500,restart_to=pgs_half.restart"
  --case "pgs_rest:1:${_pgs_l},nsteps=2500,restart_from=pgs_half.restart"
  --case "pgs_from_stock:1:${_pgs_l},nsteps=2500,restart_from=stock_half.restart"
  --agree "pgs=stock:1e-10" --agree "pgs_np2=pgs:1e-10" --agree "reset_np2=reset:1e-10"
  --agree "pgs_rest=stock_rest:1e-10" --agree "pgs_from_stock=stock_rest:1e-10")

# Torque-free tumbling about the intermediate axis, 1e5 steps.
movbed_clump_test(rotate LABELS quick ARGS --columns id,omega,angmom
  --case "stock:1:${_stock}" --case "pgs_template:1:clumpfix=multisphere/pgs,options=mass_properties template"
  --case "pgs:1:clumpfix=multisphere/pgs"
  --conserve "pgs:1e-6" --agree "pgs_template=stock:1e-10")

# Head-on wall impact of a one-sphere clump.
movbed_clump_test(impact LABELS quick ARGS
  --case "stock:1:${_stock}"
  --case "pgs_template:1:clumpfix=multisphere/pgs,options=mass_properties template"
  --case "pgs:1:clumpfix=multisphere/pgs"
  --case "pgs_e09:1:clumpfix=multisphere/pgs,restitution=0.9"
  --case "elastic:1:clumpfix=multisphere/pgs,restitution=1.0,friction=0"
  --agree "pgs_template=stock:1e-8" --restitution "pgs:0.5:0.02"
  --restitution "pgs_e09:0.9:0.02" --restitution "elastic:1:1e-6:energy")

# Clumps fed by fix insert/stream (in.stream): streaming at the insertion velocity until each
# crosses the face, then falling onto the floor and onto the batches before. The movbed
# integrator's streaming bodies against stock's, at 1 and 2 ranks (insertion differs by rank:
# each rank count against stock's) and 2 threads. Up to step 4500 (the third batch inserted at
# step 4001, the second landing on the first): from there the order of the pair forces' sums
# (stock's neighbour lists, the fix's pair table) grows from round-off by about 10 times every
# 250 steps of contact.
set(_pgs_template "clumpfix=multisphere/pgs,options=history liggghts mass_properties template")
movbed_clump_test(stream LABELS quick ARGS
  --case "stock:1:${_stock}" --case "pgs:1:${_pgs_template}"
  --case "pgs_threads2:1:${_pgs_template} threads 2"
  --case "stock_np2:2:${_stock}" --case "pgs_np2:2:${_pgs_template}"
  --agree "pgs=stock:1e-10:4500" --agree "pgs_threads2=pgs:0"
  --agree "pgs_np2=stock_np2:1e-10:4500")

# ---- fix multisphere/pgs: clear errors, no silent loss ----
set(_inputs ${CMAKE_CURRENT_SOURCE_DIR}/inputs)
movbed_add_test(NAME styles.multisphere_pgs.lost_error NP 1 LABELS quick
  DRIVER ${_check} --copy ${_inputs} --rc nonzero
    --expect "clump 1 lost a sphere or left the domain at step [0-9]+ \\(last centre of mass 0\\.0[89]"
    -- $<TARGET_FILE:movbed> -in in.lost -var clumpfix multisphere/pgs -log none)
movbed_add_test(NAME styles.multisphere_pgs.lost_delete NP 1 LABELS quick
  DRIVER ${_check} --copy ${_inputs}
    --expect "1 clump\\(s\\) lost a sphere or left the domain at step [0-9]+ and were deleted"
    --expect "^ +2000 +0 +1 +0.158[0-9]* *$"
    -- $<TARGET_FILE:movbed> -in in.lost -var clumpfix multisphere/pgs -var options "lost delete"
       -log none)

set(_ms "units si\\natom_style sphere\\natom_modify map array sort 0 0\\nnewton off\\ncommunicate single vel yes\\nregion r block 0 1 0 1 0 1 units box\\ncreate_box 1 r\\nfix m1 all property/global youngsModulus peratomtype 5e7\\nfix m2 all property/global poissonsRatio peratomtype 0.25\\nfix m3 all property/global coefficientRestitution peratomtypepair 1 0.5\\nfix m4 all property/global coefficientFriction peratomtypepair 1 0.5")
# movbed_pgs_error(<name> <extra input lines> <expected regex>)
function(movbed_pgs_error name lines regex)
  movbed_add_test(NAME styles.multisphere_pgs.error.${name} NP 1 LABELS quick
    DRIVER ${_check} --rc nonzero --input "in.${name}=${lines}" --expect "${regex}"
    -- $<TARGET_FILE:movbed> -in in.${name} -log none)
endfunction()
movbed_pgs_error(keyword "${_ms}\\npair_style none\\nfix c all multisphere/pgs histroy reset"
  "unknown keyword 'histroy' \\(allowed: history, lost, lost_limit, max_overlap, mass_properties, threads")
movbed_pgs_error(value "${_ms}\\npair_style none\\nfix c all multisphere/pgs history sticky"
  "keyword 'history' expects reset.liggghts, got 'sticky'")
movbed_pgs_error(threads "${_ms}\\npair_style none\\nfix c all multisphere/pgs threads 0"
  "keyword 'threads' expects an integer 1..1024, got '0'")
movbed_pgs_error(pair_style "${_ms}\\ncreate_atoms 1 single 0.5 0.5 0.5 units box\\nset atom * diameter 0.01 density 2500\\nneighbor 0.003 bin\\npair_style gran model hertz tangential history\\npair_coeff * *\\nfix c all multisphere/pgs\\nrun 0"
  "computes the clump contacts itself: use 'pair_style none' \\(found pair_style gran\\)")
movbed_pgs_error(newton "units si\\natom_style sphere\\natom_modify map array\\nnewton on\\nregion r block 0 1 0 1 0 1 units box\\ncreate_box 1 r\\npair_style none\\nfix c all multisphere/pgs\\nrun 0"
  "requires newton 'off'")
movbed_pgs_error(atom_style "units si\\natom_style atomic\\natom_modify map array\\nnewton off\\nregion r block 0 1 0 1 0 1 units box\\ncreate_box 1 r\\npair_style none\\nfix c all multisphere/pgs\\nrun 0"
  "needs 'atom_style sphere' \\(radius, rmass, omega\\)")
movbed_pgs_error(map "units si\\natom_style sphere\\nnewton off\\nregion r block 0 1 0 1 0 1 units box\\ncreate_box 1 r\\npair_style none\\nfix c all multisphere/pgs\\nrun 0"
  "requires an 'atom_modify map' command")
movbed_pgs_error(material "units si\\natom_style sphere\\natom_modify map array\\nnewton off\\ncommunicate single vel yes\\nregion r block 0 1 0 1 0 1 units box\\ncreate_box 1 r\\npair_style none\\nfix c all multisphere/pgs\\nrun 0"
  "needs 'fix ID all property/global youngsModulus peratomtype' with 1 values")
movbed_pgs_error(restitution "${_ms}\\nfix m3 all property/global coefficientRestitution peratomtypepair 1 1.5\\npair_style none\\nfix c all multisphere/pgs\\nrun 0"
  "0.05 < coefficientRestitution <= 1 required, got 1.5")

# Stock's keywords are accepted leading the line, where stock's own reader used to take them
# (LIGGGHTS 3.8.0 rejects 'allow_heatsource no' there), and after movbed's.
movbed_add_test(NAME styles.multisphere_pgs.stock_keywords NP 1 LABELS quick
  DRIVER ${_check} --input "in.stock_keywords=${_ms}\\nneighbor 0.003 bin\\npair_style none\\nfix c all multisphere/pgs allow_heatsource no allow_group_and_set yes history reset allow_heatsource no\\nrun 0"
  --expect "Loop time of" -- $<TARGET_FILE:movbed> -in in.stock_keywords -log none)
# keyword values: tests/regression/bad_inputs.txt; what 'sleep yes' needs besides:
movbed_pgs_error(sleep_stock "${_ms}\npair_style none\nfix c all multisphere/pgs sleep yes integrator stock\nrun 0"
  "keyword 'sleep yes' needs 'integrator movbed'")
movbed_pgs_error(sleep_gravity "${_ms}\npair_style none\nfix c all multisphere/pgs sleep yes\nrun 0"
  "keyword 'sleep yes' needs fix gravity")
movbed_pgs_error(max_overlap "${_ms}\npair_style none\nfix c all multisphere/pgs max_overlap 2"
  "keyword 'max_overlap' expects a number in .0, 1., got '2'")
movbed_pgs_error(lost_limit "${_ms}\npair_style none\nfix c all multisphere/pgs lost_limit 0"
  "keyword 'lost_limit' expects a number in .0, 1., got '0'")
# Stock commands that need pair gran (issue 11, item 5): the error names what to use, whether
# the command comes before the clump fix (its constructor) or after it (its init).
movbed_pgs_error(check_timestep_before "${_ms}\npair_style none\nfix ts all check/timestep/gran 1000 0.1 0.1\nfix c all multisphere/pgs\nrun 0"
  "fix check/timestep/gran needs pair gran, which fix multisphere/pgs replaces \\(pair_style none\\): use 'fix ID all check/timestep/pgs nevery fraction_r fraction_h")
movbed_pgs_error(check_timestep_after "${_ms}\npair_style none\nfix c all multisphere/pgs\nfix ts all check/timestep/gran 1000 0.1 0.1\nrun 0"
  "fix check/timestep/gran needs pair gran, which fix multisphere/pgs replaces")
movbed_pgs_error(contact_atom "${_ms}\npair_style none\nfix c all multisphere/pgs\ncompute n all contact/atom\nrun 0"
  "compute contact/atom needs pair gran, which fix multisphere/pgs replaces.*f_ID\\[3\\]")
movbed_pgs_error(check_timestep_nevery "${_ms}\npair_style none\nfix ts all check/timestep/pgs 0 0.1 0.1"
  "Illegal fix check/timestep/pgs command: keyword 'nevery' expects an integer 1..1000000000, got '0'")
movbed_pgs_error(check_timestep_keyword "${_ms}\npair_style none\nfix ts all check/timestep/pgs 10 0.1 0.1 warm no"
  "unknown keyword 'warm' \\(allowed: warn, error, vmax\\)")
movbed_pgs_error(check_timestep_error "${_ms}\ncreate_atoms 1 single 0.5 0.5 0.5 units box\nset atom * diameter 0.01 density 2500\nneighbor 0.003 bin\npair_style none\nfix ts all check/timestep/pgs 1 0.1 0.1 error yes\ntimestep 1e-4\nrun 1"
  "fix check/timestep/pgs at step 1: time step is [0-9.]+ % of the Rayleigh time \\(limit 10 %\\)")
# The default of every `threads` keyword, OMP_NUM_THREADS, within the keyword's range; a given
# `threads` overrides it.
movbed_add_test(NAME styles.threads_default_range NP 1 LABELS quick
  DRIVER ${_check} --rc nonzero
    --input "in.pgs=${_ms}\\npair_style none\\nfix c all multisphere/pgs"
    --expect "fix multisphere/pgs command: keyword 'threads' is not given, and its default, OMP_NUM_THREADS=2000, is above its range 1..1024"
    -- env OMP_NUM_THREADS=2000 $<TARGET_FILE:movbed> -in in.pgs -log none)
movbed_add_test(NAME styles.threads_default_range.fluid NP 1 LABELS quick
  DRIVER ${_check} --rc nonzero
    --input "in.fluid=${_ms}\\nfix f all movbed/fluid cells 4 4 4"
    --expect "fix movbed/fluid command: keyword 'threads' is not given, and its default, OMP_NUM_THREADS=2000, is above its range 1..1024"
    -- env OMP_NUM_THREADS=2000 $<TARGET_FILE:movbed> -in in.fluid -log none)
movbed_add_test(NAME styles.threads_default_range.given NP 1 LABELS quick
  DRIVER ${_check} --reject "ERROR"
    --input "in.pgs=${_ms}\\npair_style none\\nfix c all multisphere/pgs threads 1\\nfix f all movbed/fluid cells 4 4 4 threads 1"
    -- env OMP_NUM_THREADS=2000 $<TARGET_FILE:movbed> -in in.pgs -log none)

# A run gone wrong (issue 11, item 5), on the scene of in.lost: a time step beyond the Rayleigh
# time stops at set-up, one above 20 % of it warns; clumps placed on each other stop with the
# pair; 'lost delete' stops when most clumps go at once unless lost_limit allows it; a restart
# file cut short is named as such, not as a lost clump.
function(movbed_lost_case name rc)
  movbed_add_test(NAME styles.multisphere_pgs.${name} NP 1 LABELS quick
    DRIVER ${_check} --copy ${_inputs} --rc ${rc} ${ARGN})
endfunction()
movbed_lost_case(rayleigh_error nonzero
  --expect "ERROR: fix multisphere/pgs: the time step 0.001 s is 317 % of the Rayleigh time 0.000315[0-9]* s of the smallest sphere \\(radius 0.008 m, density 2650 kg/m\\^3, atom type 1\\): contacts cannot be resolved"
  -- $<TARGET_FILE:movbed> -in in.lost -var clumpfix multisphere/pgs -var dt 1e-3 -log none)
movbed_lost_case(rayleigh_warning 0
  --expect "WARNING: fix multisphere/pgs: the time step 0.0002 s is 63 % of the Rayleigh time"
  --expect "^ +2000 +0 +1 +0.634[0-9]* *$"
  -- $<TARGET_FILE:movbed> -in in.lost -var clumpfix multisphere/pgs -var dt 2e-4
     -var options "lost delete" -log none)
movbed_lost_case(overlap nonzero
  --expect "at step 1 spheres [0-9]+ \\(clump 1\\) at .* and [0-9]+ \\(clump 2\\) overlap by [0-9]+ % of the smaller radius \\(limit 50 %, keyword max_overlap\\)"
  -- $<TARGET_FILE:movbed> -in in.lost -var clumpfix multisphere/pgs -var n 2
     -var overlapcheck no -log none)
movbed_lost_case(lost_limit nonzero
  --expect "ERROR: fix multisphere/pgs: [0-9] of 9 clumps lost within 100 steps \\(step [0-9]+\\), more than lost_limit 0.1 of them"
  -- $<TARGET_FILE:movbed> -in in.lost -var clumpfix multisphere/pgs -var n 9 -var at wall
     -var options "lost delete" -log none)
movbed_lost_case(lost_limit_raised 0
  --expect "^ +2000 +0 +9 +0.158[0-9]* *$"
  -- $<TARGET_FILE:movbed> -in in.lost -var clumpfix multisphere/pgs -var n 9 -var at wall
     -var options "lost delete lost_limit 1" -log none)
movbed_lost_case(damaged_restart nonzero
  --expect "1 clump\\(s\\) have lost spheres right after read_restart \\(set-up of step 1\\): the restart file is damaged"
  --reject "lost a sphere or left the domain"
  -- sh -c "$<TARGET_FILE:movbed> -in in.collide.setup -var pairstyle gran -log none > /dev/null && truncate -s -100 collide.restart && $<TARGET_FILE:movbed> -in in.collide -var clumpfix multisphere/pgs -var pairstyle none -var options '' -var tag x -log none")

# Template mass properties: a Monte Carlo estimate worse than 1 % is reported.
movbed_add_test(NAME styles.multisphere_pgs.template_warning NP 1 LABELS quick
  DRIVER ${_check}
    --input "in.lowntry=${_ms}\\nneighbor 0.003 bin\\npair_style none\\nfix pts all particletemplate/multisphere 67867967 atom_type 1 density constant 2650 nspheres 3 ntry 2000 spheres 0 0 0 0.02 0.02 0 0 0.015 0 0.025 0.01 0.012 type 1\\nfix c all multisphere/pgs\\nrun 0"
    --expect "WARNING: fix multisphere/pgs: template pts: exact volume [0-9.e+-]+ m\\^3 \\(template [0-9.e+-]+, [0-9.]+ %\\), principal moments"
    -- $<TARGET_FILE:movbed> -in in.lowntry -log none)

# More threads than the cores a rank may run on (here: taskset to one core) is named, with what
# to do; with as many cores as threads it is not.
set(_threads_in "in.threads=${_ms}\\nneighbor 0.003 bin\\npair_style none\\nfix c all multisphere/pgs threads 2\\nrun 0")
movbed_add_test(NAME styles.multisphere_pgs.threads_cores NP 1 LABELS quick
  DRIVER ${_check} --input "${_threads_in}"
    --expect "WARNING: fix multisphere/pgs: threads 2, but a rank may run on only 1 core\\(s\\).*Give every rank 2 cores"
    -- taskset -c 0 $<TARGET_FILE:movbed> -in in.threads -log none)
movbed_add_test(NAME styles.multisphere_pgs.threads_cores_enough NP 1 LABELS quick
  DRIVER ${_check} --input "${_threads_in}" --reject "run on only"
    -- taskset -c 0,1 $<TARGET_FILE:movbed> -in in.threads -log none)
# Two ranks free to use both cores (Open MPI's --bind-to none), each with threads 2: each rank
# has the cores for its threads, but the node has 4 threads on 2 cores, which is named.
if(MPIEXEC_EXECUTABLE MATCHES "mpiexec|mpirun")
  movbed_mpiexec_command(_np2 2)
  movbed_add_test(NAME styles.multisphere_pgs.threads_node NP 2 LABELS quick
    DRIVER ${_check} --input "${_threads_in}"
      --expect "WARNING: fix multisphere/pgs: threads 2 on each of the 2 ranks of a node make 4 threads, but those ranks may run on only 2 core\\(s\\) together.*Lower threads to 1"
      --reject "a rank may run on only"
      -- taskset -c 0,1 ${_np2} --bind-to none
         $<TARGET_FILE:movbed> -in in.threads -log none)
endif()

# The fluid (fix movbed/fluid) through input scripts: verification cases, decomposition, restart
# (fluid_cases.py says what each checks), and its input errors.
set(_fluid ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/fluid_cases.py
    --movbed $<TARGET_FILE:movbed> --mpiexec ${MPIEXEC_EXECUTABLE})
movbed_add_test(NAME fluid.cavity_re100 NP 1 LABELS quick TIMEOUT 1200
  DRIVER ${_fluid} cavity --re 100 --cells 16 32 64 128 --time 20 --limit 0.02 --order 1.8)
movbed_add_test(NAME fluid.cavity_re1000 NP 1 LABELS long TIMEOUT 3600
  DRIVER ${_fluid} cavity --re 1000 --cells 32 64 128 --time 60 --limit 0.05 --order 1.5)
movbed_add_test(NAME fluid.dam_break NP 1 LABELS quick TIMEOUT 1200
  DRIVER ${_fluid} dam_break --cells 144 --time 0.26 --cfl 0.5 --limit 0.05 --volume 1e-10
         --vof thinc donor)
movbed_add_test(NAME fluid.water_balance NP 1 2 LABELS quick
  DRIVER ${_fluid} balance --np @NP@ --cells 32 --time 2 --limit 1e-10 --vof thinc donor)
movbed_add_test(NAME fluid.reference_dam_break NP 1 2 LABELS quick
  DRIVER ${_fluid} reference --np @NP@ --cells 48 --time 0.26 --limit 1e-6 --vof thinc donor
         --projections 1 3)
movbed_add_test(NAME fluid.decompose NP 2 LABELS quick
  DRIVER ${_fluid} decompose --time 0.05 --limit 1e-10 --grids "1 1 1" "2 1 1" "1 2 1" "1 1 2")
movbed_add_test(NAME fluid.restart NP 1 2 LABELS quick
  DRIVER ${_fluid} restart --np @NP@ --time 0.025)
movbed_add_test(NAME fluid.restart_np2_to_np1 NP 2 LABELS quick
  DRIVER ${_fluid} restart --np 2 --np-read 1 --time 0.025 --limit 1e-10)
movbed_add_test(NAME fluid.initial_flow NP 1 2 LABELS quick
  DRIVER ${_fluid} initial_flow --np @NP@ --limit 1e-12)

string(CONCAT _fluid_box "units si\\natom_style sphere\\natom_modify map array sort 0 0\\n"
  "boundary f f f\\nregion b block 0 1 0 1 0 1 units box\\ncreate_box 1 b\\n"
  "region w block 0 0.5 0 1 0 0.5 units box")
set(_fluid_run "\\ntimestep 0.01\\nrun 1")
function(movbed_fluid_error name fix_args expect)
  movbed_add_test(NAME fluid.error.${name} NP 1 LABELS quick
    DRIVER ${_check} --rc nonzero
           --input "in.bad=${_fluid_box}\\nfix f all movbed/fluid ${fix_args}${_fluid_run}"
           --expect "${expect}"
           -- $<TARGET_FILE:movbed> -in in.bad)
endfunction()
# fix movbed/fluid: more threads than a rank's cores is named, as for fix multisphere/pgs.
movbed_add_test(NAME fluid.threads_cores NP 1 LABELS quick
  DRIVER ${_check}
         --input "in.threads=${_fluid_box}\\nfix f all movbed/fluid cells 8 8 8 threads 2${_fluid_run}"
         --expect "WARNING: fix movbed/fluid: threads 2, but a rank may run on only 1 core\\(s\\)"
         -- taskset -c 0 $<TARGET_FILE:movbed> -in in.threads -log none)
# Every keyword of every movbed command refuses bad input with a clean error (table
# bad_inputs.txt); a keyword without a line there fails the test (issue 11, "Also").
movbed_add_test(NAME input.bad_inputs NP 1 LABELS quick
  DRIVER ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/bad_inputs.py
    --movbed $<TARGET_FILE:movbed> --work work)
# np1 against np2 in a sloshing tank parts exactly as np1 against a 1e-14 perturbation of
# gravity does: round-off amplified by the breaking wave, not a decomposition defect (issue 11,
# item 7; bench/reproducibility/run.sh draws the curves into docs/benchmarks/reproducibility.md).
movbed_add_test(NAME fluid.reproducibility NP 2 LABELS quick
  DRIVER ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/bench/reproducibility/slosh.py
    --movbed $<TARGET_FILE:movbed> --mpiexec ${MPIEXEC_EXECUTABLE} --work slosh --T 1.6 --check)
movbed_add_test(NAME fluid.blowup_stops NP 1 2 LABELS quick
  DRIVER ${_check} --copy ${_inputs} --rc nonzero
    --expect "the time step collapsed to [0-9.e+-]+ s before step [0-9]+ .*dt_min [0-9.e+-]+ s, 1e-6 of the first step.: advective rate [0-9.e+-]+ 1/s in cell .*field u: the flow is blowing up"
    --reject "pressure solve"
    -- ${MPIEXEC_EXECUTABLE} -np @NP@ $<TARGET_FILE:movbed> -in in.fluid_blowup -log none)
movbed_fluid_error(gravity "cells 8 8 8 gravity 0 0 -1e12"
  "gravity: each component must be within .-1e6 m/s.2, got -1e.12")
movbed_fluid_error(dt_min "cells 8 8 8 dt_max 0.1 dt_min 0.2"
  "dt_min: must be >= 0 s and below dt_max, got 0.2")
movbed_fluid_error(cells_and_dx "cells 8 8 8 dx 0.125"
  "give the grid by 'cells nx ny nz' or by 'dx h', not both")
movbed_fluid_error(twice "cells 8 8 8 cfl 0.5 cfl 0.4" "keyword 'cfl' given twice")
movbed_fluid_error(face_twice "cells 8 8 8 boundary zhi atmosphere boundary zhi wall"
  "keyword 'boundary zhi' given twice .one kind per face.")
movbed_fluid_error(lid_normal "cells 8 8 8 boundary zhi lid 1 0 0.5"
  "keyword 'boundary zhi lid': a lid moves along the face. its z velocity must be 0, got 0.5")
movbed_fluid_error(negative_inflow "cells 8 8 8 boundary xlo inflow velocity -1 boundary xhi outflow"
  "keyword 'boundary xlo inflow velocity' must be > 0 m/s .into the box")
movbed_fluid_error(output_folder "cells 8 8 8 output 1 /nonexistent/movbed/f"
  "keyword 'output': the folder '/nonexistent/movbed/' does not exist or is not writable")
movbed_fluid_error(restart_folder "cells 8 8 8 restart 1 /nonexistent/movbed/r"
  "keyword 'restart': the folder '/nonexistent/movbed/' does not exist or is not writable")
movbed_fluid_error(memory "cells 100000 100000 10000"
  "keyword 'cells': the grid of 100000 x 100000 x 10000 cells does not fit in memory: about [0-9.e+]+ GB per rank")
movbed_add_test(NAME fluid.warning.empty_water NP 1 LABELS quick
  DRIVER ${_check}
    --input "in.dry=${_fluid_box}\\nregion far block 5 6 5 6 5 6 units box\\nfix f all movbed/fluid cells 8 8 8 water far${_fluid_run}"
    --expect "WARNING: fix movbed/fluid: keyword 'water': region 'far' holds no cell of the box"
    -- $<TARGET_FILE:movbed> -in in.dry)
movbed_add_test(NAME fluid.damaged_restart NP 1 2 LABELS quick
  DRIVER ${_fluid} damaged_restart --np @NP@ --time 0.025)
movbed_fluid_error(keyword "cells 8 8 8 colour blue"
  "unknown keyword .colour. .allowed: every, cells")
movbed_fluid_error(density "cells 8 8 8 rho_water -1"
  "rho_water: density must be > 0 kg/m.3, got -1")
movbed_fluid_error(cfl "cells 8 8 8 cfl 1.5" "cfl: Courant number must be in .0, 1., got 1.5")
movbed_fluid_error(region "cells 8 8 8 water lake" "keyword 'water': region 'lake' does not exist")
movbed_fluid_error(grid "dx 0.3" "keyword 'dx': grid: .*does not divide")
movbed_fluid_error(no_grid "every 2" "the grid is not set: give 'cells nx ny nz' or 'dx h'")
movbed_fluid_error(boundary "cells 8 8 8 boundary zhi ocean"
  "keyword 'boundary zhi' expects wall.lid ux uy uz.slip")
movbed_fluid_error(periodic "cells 8 8 8 boundary xlo periodic boundary xhi periodic"
  "the face is not periodic in LIGGGHTS")
movbed_fluid_error(output_every "cells 8 8 8 every 4 output 6 f"
  "keyword 'output': every 6 DEM steps is not a multiple of 'every 4'")
movbed_fluid_error(inflow "cells 8 8 8 boundary xlo inflow velocity 1"
  "boundary: an inflow face needs an outflow or atmosphere face")
movbed_fluid_error(depth "cells 8 8 8 boundary xlo inflow discharge 1 depth 2 boundary xhi outflow"
  "keyword 'boundary xlo inflow depth': 2.000000 m exceeds the box height 1.000000 m")

# ---- The particle-fluid coupling (fix movbed/fluid couple, issue 8): coupled_cases.py says
# what each case checks and its oracle; every case at 1 and 2 ranks. ----
set(_coupled ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/coupled_cases.py
    --movbed $<TARGET_FILE:movbed> --mpiexec ${MPIEXEC_EXECUTABLE} --np @NP@)
foreach(kind sphere clump)
  movbed_add_test(NAME coupler.archimedes.${kind} NP 1 2 LABELS quick
    DRIVER ${_coupled} archimedes --kind ${kind} --n 8 --limit 0.01 --umax 1e-6)
endforeach()
# The demo's channel (cases/channel/run.sh) at 1 and 2 ranks from the same bed: equal after the
# first two coupling intervals to the pressure tolerance (issue 12; measured 1.4e-14, 3.3e-15).
movbed_add_test(NAME channel.ranks NP 2 LABELS quick
  DRIVER ${_coupled} channel --agree 1e-10)
# The channel's grain sizes: the templates' axes (tools/channel_templates.py) and the sieve size
# the post-processing's formulas take (tools/channel_post.py)
movbed_add_test(NAME channel.grain_sizes NP 1 LABELS quick
  DRIVER ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/channel_tools.py --work .)
# The channel's physics against bedload and flow-resistance relations (long: 20 s and 6 s of flow
# at 2 ranks, about 16 and 3 minutes here; numbers in cases/channel/README.md).
movbed_add_test(NAME channel.physics_recirculating NP 2 LABELS long TIMEOUT 3600
  DRIVER ${_coupled} channel_physics --setup recirculating --time 20)
movbed_add_test(NAME channel.physics_open NP 2 LABELS long TIMEOUT 3600
  DRIVER ${_coupled} channel_physics --setup open --time 6)
# the flow resistance of the fixed bed (FIXED=1) at the seed's resolution, D_min/4, over a
# water-worked bed: 6 s of the demo's moving bed (15 mm cells), settled again, then held at rest
# (about 4 + 25 minutes here)
movbed_add_test(NAME channel.physics_fixed NP 2 LABELS long TIMEOUT 3600
  DRIVER ${_coupled} channel_physics --setup recirculating --fixed --time 6 --dx 0.0075
  --worked 6)
# --buoyancy 0.005: the solid fraction's volume accuracy from four cells per diameter
# (coupler.solid_fraction); the bed's clumps are 40 and 70 mm in cells of 10 mm. The faces next to
# the floor hold the floor cells' solid as well as their own (up to 1.5 face volumes): when
# they were capped at one, this bed's buoyancy came to 0.988 (0.973 with zrange)
movbed_add_test(NAME coupler.resting_bed NP 1 2 LABELS quick TIMEOUT 900
  DRIVER ${_coupled} bed --time 1 --limit 1e-3 --umax 1e-4 --buoyancy 0.005)
# the same bed settled and watched in a fluid grid that leaves out its lowest layer and the
# air below the box top (fix movbed/fluid zrange 0.01 0.34: the floor through the clumps lying
# on the box floor, below their centres; the lid above the water at 0.3 m). With the floor at
# 0.02 m, above most of those clumps, the bed stays at rest to 1e-8 m (before the walls resisted
# rolling, a rod rolling on the floor there moved 1.3 mm in the 1 s: bed_walls.in)
movbed_add_test(NAME coupler.resting_bed_zrange NP 1 2 LABELS quick TIMEOUT 900
  DRIVER ${_coupled} bed --time 1 --limit 1e-3 --umax 1e-4 --buoyancy 0.005
  --zrange "0.01 0.34")
# a rod lying on the floor of still water, free to roll: 0.010 D at 1 rank and 0.016 D at 2 in 1 s
# (the virtual fluid's weight at the centroid of each face's solid); 0.098 D and 0.051 D with the
# face centres as its arms
movbed_add_test(NAME coupler.rod_floor NP 1 2 LABELS quick
  DRIVER ${_coupled} rod_floor --time 1 --limit 0.025)
movbed_add_test(NAME coupler.shear_rotation NP 1 2 LABELS quick
  DRIVER ${_coupled} shear --n 6 --time 4 --limit 0.05)
movbed_add_test(NAME coupler.momentum NP 1 2 LABELS quick
  DRIVER ${_coupled} momentum --time 0.2 --limit 1e-10)
movbed_add_test(NAME coupler.restart NP 1 2 LABELS quick
  DRIVER ${_coupled} restart --steps 2000)
movbed_add_test(NAME coupler.restart_np2_to_np1 NP 2 LABELS quick
  DRIVER ${_coupled} restart --steps 2000 --np-read 1 --limit 1e-8)
foreach(variant drop d4 cross)
  movbed_add_test(NAME coupler.hard.${variant} NP 2 LABELS quick
    DRIVER ${_coupled} hard --variant ${variant} --steps 8000 --vmax 3 --limit 1e-10 --agree 1e-6)
endforeach()
# ten Cate et al. (2002) settling sphere: E4 at 8 cells per diameter in CI, held to the 3 % goal
# (the 5 % limit is asked at 12 and more; bench/coupled measured -2.2 % at 8), E1 and E4 at 12
# as long variants (bench/coupled).
movbed_add_test(NAME coupler.settling_e4_n8 NP 1 2 LABELS quick TIMEOUT 1200
  DRIVER ${_coupled} settling --case-name E4 --n 8 --limit 0.03)
foreach(case E1 E4)
  movbed_add_test(NAME coupler.settling_${case}_n12 NP 2 LABELS long TIMEOUT 7200
    DRIVER ${_coupled} settling --case-name ${case} --n 12 --limit 0.05)
endforeach()

# The same coupled drop (a clump falling from the air into water) with stock fix multisphere
# (pair gran) and fix multisphere/pgs (history liggghts): the same trajectory to round-off (the
# contact arithmetic is stock's), and at 2 ranks as at 1.
movbed_clump_test(couple LABELS quick ARGS
  --case "setup:1:script=in.couple.setup,pairstyle=gran"
  --case "stock:1:${_stock}" --case "pgs:1:${_pgs_l}" --case "pgs_np2:2:${_pgs_l}"
  --agree "pgs=stock:1e-12" --agree "pgs_np2=pgs:1e-6"
  --expect "pgs:balance error [-+0-9.e]+ m.3 .relative [-+]?[0-9.]+e-1[0-9]")

# Coupling input errors and warnings: a sphere (D = 20 mm) in a 0.1 m box of water.
string(CONCAT _couple_box "units si\\natom_style sphere\\natom_modify map array sort 0 0\\n"
  "newton off\\ncommunicate single vel @VEL@\\nboundary f f f\\n"
  "region b block 0 0.1 0 0.1 0 0.1 units box\\ncreate_box 1 b\\n"
  "create_atoms 1 single 0.05 0.05 0.05 units box\\nset atom 1 diameter 0.02 density 2000\\n"
  "fix m1 all property/global youngsModulus peratomtype 5e7\\n"
  "fix m2 all property/global poissonsRatio peratomtype 0.25\\n"
  "fix m3 all property/global coefficientRestitution peratomtypepair 1 0.5\\n"
  "fix m4 all property/global coefficientFriction peratomtypepair 1 0.5\\n"
  "@PAIR@\\nneighbor 0.001 bin\\n"
  "fix g all gravity 9.81 vector 0 0 -1\\nfix s all nve/sphere\\ntimestep 1e-4")
# movbed_couple_error(<name> <np> <vel> <fix keywords> <expected regex> [rc])
function(movbed_couple_error name np vel keywords expect)
  set(rc nonzero)
  if(ARGC GREATER 5)
    set(rc ${ARGV5})
  endif()
  string(REPLACE "@VEL@" "${vel}" box "${_couple_box}")
  set(pair "pair_style gran model hertz tangential history\\npair_coeff * *")
  if(vel STREQUAL "no")  # pair gran itself needs ghost velocities
    set(pair "pair_style none")
  endif()
  string(REPLACE "@PAIR@" "${pair}" box "${box}")
  movbed_add_test(NAME coupler.error.${name} NP ${np} LABELS quick
    DRIVER ${_check} --rc ${rc}
      --input "in.bad=${box}\\nfix f all movbed/fluid vof none ${keywords}\\nrun 20"
      --expect "${expect}"
      -- ${MPIEXEC_EXECUTABLE} -np @NP@ $<TARGET_FILE:movbed> -in in.bad -log none)
endfunction()
movbed_couple_error(missing_fix 1 yes "cells 10 10 10 couple grains"
  "keyword 'couple': fix 'grains' does not exist")
movbed_couple_error(not_integrator 1 yes "cells 10 10 10 couple g"
  "keyword 'couple': fix 'g' has style 'gravity', not a particle integrator .allowed: multisphere")
movbed_couple_error(ghost_velocity 1 no "cells 10 10 10 couple s"
  "keyword 'couple' needs 'communicate single vel yes'")
movbed_couple_error(ghost_cutoff 2 yes "cells 5 5 5 couple s"
  "the ghost cut-off [0-9.e-]+ m is shorter than the coupling needs, 0.05 m .largest sphere radius 0.01 m . 2 fluid cells of 0.02 m.: set it with 'communicate single vel yes cutoff 0.05'")
movbed_couple_error(interval 1 yes "cells 10 10 10 every 5000 mu_water 1 couple s"
  "the coupling interval every x timestep = 0.5 s exceeds the Stokes relaxation time of the smallest particle, 0.0555556 s")
# the interval follows the fluid's stable step (one fluid step per interval) ...
movbed_couple_error(interval_follows 1 yes "cells 10 10 10 every 20 dt_max 0.0005 couple s"
  "fix movbed/fluid: coupling interval 5 DEM steps .0.0005 s, 4 per 'every 20'. from step 0: the fluid's stable step is 0.0005 s" 0)
# ... down to one DEM step; below that the run warns
movbed_couple_error(substeps 1 yes "cells 10 10 10 every 20 dt_max 0.00004 couple s"
  "WARNING: fix movbed/fluid: the fluid needed 3 steps .stable step 4e-05 s. for the coupling interval of 0.0001 s .1 DEM steps.: the particles stay frozen over several fluid steps.*lower the timestep to 4e-05 s or less" 0)
movbed_couple_error(coarse_cells 1 yes "cells 4 4 4 couple s"
  "WARNING: fix movbed/fluid: the smallest coupled sphere spans D/dx = 0.8 cells .*fluid cells are larger than the sphere" 0)
