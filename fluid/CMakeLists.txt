# movbed::fluid: the LIGGGHTS-free LES/VOF library (docs/theory/fluid.md).
add_library(movbed_fluid STATIC
  src/grid.cpp
  src/decomposition.cpp
  src/params.cpp
  src/comm/halo.cpp
  src/bc/boundary.cpp
  src/kernels/immersed.cpp
  src/kernels/momentum.cpp
  src/kernels/properties.cpp
  src/kernels/vof.cpp
  src/pressure/pressure.cpp
  src/stages/solver.cpp
  src/stages/checks.cpp
  src/io/hdf5_io.cpp)
add_library(movbed::fluid ALIAS movbed_fluid)
target_include_directories(movbed_fluid PUBLIC include)
target_link_libraries(movbed_fluid PUBLIC MPI::MPI_CXX OpenMP::OpenMP_CXX PRIVATE HDF5::HDF5)
movbed_target_warnings(movbed_fluid)

# The pressure backends (src/pressure/pressure_backend.h): pressure_hypre.cpp compiled once per
# hypre build, Debian's serial one always, the OpenMP one (renamed symbols) when
# scripts/build-hypre.sh has built it.
function(movbed_pressure_backend name hypre_target)
  add_library(movbed_pressure_${name} OBJECT src/pressure/pressure_hypre.cpp)
  target_include_directories(movbed_pressure_${name} PRIVATE include)
  target_compile_definitions(movbed_pressure_${name} PRIVATE MOVBED_HYPRE_NS=hypre_${name})
  target_link_libraries(movbed_pressure_${name} PRIVATE MPI::MPI_CXX OpenMP::OpenMP_CXX
                                                        ${hypre_target})
  movbed_target_warnings(movbed_pressure_${name})
  target_sources(movbed_fluid PRIVATE $<TARGET_OBJECTS:movbed_pressure_${name}>)
  target_link_libraries(movbed_fluid PRIVATE ${hypre_target})
endfunction()
movbed_pressure_backend(serial HYPRE::HYPRE)
if(HYPRE_OPENMP)
  movbed_pressure_backend(openmp HYPRE::openmp)
  target_compile_options(movbed_pressure_openmp PRIVATE -include ${HYPRE_OPENMP_NAMES})
  target_compile_definitions(movbed_fluid PRIVATE MOVBED_HYPRE_OPENMP)
endif()
