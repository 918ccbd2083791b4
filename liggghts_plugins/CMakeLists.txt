# LIGGGHTS styles (styles/) built on the LIGGGHTS-free clump core (clump/).

# movbed::clump: the LIGGGHTS-free clump core (no MPI, no LIGGGHTS headers).
add_library(movbed_clump STATIC
  clump/src/candidate_pairs.cpp
  clump/src/contact_batch.cpp
  clump/src/disc_union.cpp
  clump/src/mass_properties.cpp
  clump/src/near_mask.cpp
  clump/src/sorted_grid.cpp
  clump/src/contact_history.cpp
  clump/src/pair_table.cpp
  clump/src/rigid_body.cpp
  clump/src/sorted_spheres.cpp
  clump/src/spatial_order.cpp)
add_library(movbed::clump ALIAS movbed_clump)
target_include_directories(movbed_clump PUBLIC clump/include PRIVATE clump/src)
target_link_libraries(movbed_clump PRIVATE Eigen3::Eigen PUBLIC OpenMP::OpenMP_CXX)
movbed_target_warnings(movbed_clump)
# NOTE: no fused multiply-add (MOVBED_NATIVE): the integrator (rigid_body.cpp) and the contact
# kernels reproduce stock LIGGGHTS' arithmetic to the bit, and the Debian library is built
# without FMA. No errno from sqrt and no floating-point traps (neither changes a value): without
# them GCC keeps sqrt and division out of vectorised loops with selects.
# NOTE: functions start at a cache line (-falign-functions=64): the vectorised body loop of
# rigid_body.cpp (first_half_range, AVX-512 clone) took twice the time when an unrelated change
# elsewhere moved its start from a 64-byte to a 16-byte boundary (perf, bed scene, 1000 steps:
# 611-692 samples against 1368-1369, the same binary otherwise; 674-701 with this flag).
target_compile_options(movbed_clump PRIVATE -ffp-contract=off -fno-math-errno -fno-trapping-math
                                            -falign-functions=64)
# NOTE: the body loops of rigid_body.cpp run over blocks of at most 64 bodies; without a
# vectorised epilogue per loop (the few bodies left after the last full vector are done one by
# one) their AVX-512 clones are 28 + 19 KB instead of 48 + 33 KB, and the integrate stage took
# 0.163-0.164 s against 0.174 s (bench bed, 1000 steps, one pinned core, alternating).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(clump/src/rigid_body.cpp PROPERTIES COMPILE_OPTIONS
                              --param=vect-epilogues-nomask=0)
endif()

add_library(movbed_styles STATIC
  styles/compute_clump_local.cpp
  styles/fix_check_timestep_pgs.cpp
  styles/fix_multisphere_pgs.cpp
  styles/fix_multisphere_pgs_comm.cpp
  styles/fix_multisphere_pgs_integrate.cpp
  styles/fix_multisphere_pgs_sleep.cpp
  styles/fix_multisphere_pgs_walls.cpp
  styles/fix_multisphere_pgs_templates.cpp
  styles/liggghts_access.cpp
  styles/thread_cores.cpp)
add_library(movbed::styles ALIAS movbed_styles)
target_include_directories(movbed_styles PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# the generated model lists that fix_wall_gran.h needs and Debian does not install
target_include_directories(movbed_styles PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/styles/liggghts_generated)
target_link_libraries(movbed_styles PUBLIC LIGGGHTS::LIGGGHTS movbed::clump OpenMP::OpenMP_CXX
                      movbed::coupler)  # movbed/coupler/paired_comm.h: the ghost update
movbed_target_warnings(movbed_styles)
# NOTE: no fused multiply-add here either (MOVBED_NATIVE): the clump sums and the pass of fix
# gravity done by fix multisphere/pgs repeat stock LIGGGHTS' arithmetic to the bit.
target_compile_options(movbed_styles PRIVATE -ffp-contract=off)
