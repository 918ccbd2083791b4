# movbed::coupler: what joins movbed's modules to LIGGGHTS (style registration, launcher; later
# the fluid coupling fix). app/: the `movbed` executable and its style table.
add_library(movbed_coupler STATIC
  src/liggghts_private_access.cpp
  src/style_registry.cpp
  src/paired_comm.cpp
  src/launcher.cpp)
add_library(movbed::coupler ALIAS movbed_coupler)
target_include_directories(movbed_coupler PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(movbed_coupler PUBLIC LIGGGHTS::LIGGGHTS MPI::MPI_CXX)
movbed_target_warnings(movbed_coupler)

# movbed::exchange: the coupler's LIGGGHTS-free, MPI-free kernels (solid fraction of clumps,
# covered faces, per-sphere forces), tested on their own.
add_library(movbed_exchange STATIC
  src/exchange/solid_fraction.cpp
  src/exchange/covered_faces.cpp)
add_library(movbed::exchange ALIAS movbed_exchange)
target_include_directories(movbed_exchange PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(movbed_exchange PUBLIC movbed::fluid)
movbed_target_warnings(movbed_exchange)

# LIGGGHTS styles of the coupler (the fluid fix; later the coupling).
add_library(movbed_coupler_styles STATIC
  src/styles/fix_movbed_fluid.cpp
  src/styles/fix_movbed_fluid_args.cpp
  src/styles/fix_movbed_fluid_coupling.cpp)
target_include_directories(movbed_coupler_styles PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(movbed_coupler_styles PUBLIC LIGGGHTS::LIGGGHTS movbed::fluid movbed::exchange
                      movbed::styles)  # styles/keyword_reader.h
movbed_target_warnings(movbed_coupler_styles)

add_library(movbed_style_table STATIC app/style_table.cpp)
add_library(movbed::style_table ALIAS movbed_style_table)
target_include_directories(movbed_style_table PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/app)
target_link_libraries(movbed_style_table PUBLIC movbed::coupler movbed::styles movbed_coupler_styles)
movbed_target_warnings(movbed_style_table)

add_executable(movbed app/movbed.cpp)
target_link_libraries(movbed PRIVATE movbed::style_table)
set_target_properties(movbed PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
movbed_target_warnings(movbed)
install(TARGETS movbed RUNTIME DESTINATION bin)
