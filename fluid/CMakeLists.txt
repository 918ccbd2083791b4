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
  src/pressure/pressure_hypre.cpp
  src/stages/solver.cpp
  src/stages/checks.cpp
  src/io/hdf5_io.cpp)
add_library(movbed::fluid ALIAS movbed_fluid)
target_include_directories(movbed_fluid PUBLIC include)
target_link_libraries(movbed_fluid PUBLIC MPI::MPI_CXX OpenMP::OpenMP_CXX PRIVATE HYPRE::HYPRE HDF5::HDF5)
movbed_target_warnings(movbed_fluid)
