# FindHYPRE: hypre's Struct interface, which ships neither a CMake config nor pkg-config.
#   HYPRE::HYPRE   Debian's libhypre-dev (headers in /usr/include/hypre, built without OpenMP).
#   HYPRE::openmp  optional: the same hypre version built with OpenMP by scripts/build-hypre.sh
#                  into ${MOVBED_PREFIX}/hypre-<version>-openmp (/opt/movbed by default, or
#                  MOVBED_HYPRE_OPENMP_ROOT): a static archive whose symbols carry the prefix
#                  movbed_omp_, and the header of #defines that renames them in a source file
#                  (HYPRE_OPENMP_NAMES, to be included first), so that both live in one binary.
# Sets HYPRE_VERSION and HYPRE_OPENMP (ON when HYPRE::openmp exists).
find_path(HYPRE_INCLUDE_DIR NAMES HYPRE_struct_ls.h PATH_SUFFIXES hypre)
find_library(HYPRE_LIBRARY NAMES HYPRE)

function(_movbed_hypre_version include_dir out)
  file(STRINGS "${include_dir}/HYPRE_config.h" _line REGEX "define HYPRE_RELEASE_VERSION")
  string(REGEX MATCH "[0-9]+\\.[0-9]+\\.[0-9]+" _version "${_line}")
  set(${out} "${_version}" PARENT_SCOPE)
endfunction()

if(HYPRE_INCLUDE_DIR AND EXISTS "${HYPRE_INCLUDE_DIR}/HYPRE_config.h")
  _movbed_hypre_version("${HYPRE_INCLUDE_DIR}" HYPRE_VERSION)
endif()

include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(HYPRE
  REQUIRED_VARS HYPRE_LIBRARY HYPRE_INCLUDE_DIR
  VERSION_VAR HYPRE_VERSION)

if(HYPRE_FOUND AND NOT TARGET HYPRE::HYPRE)
  add_library(HYPRE::HYPRE UNKNOWN IMPORTED)
  set_target_properties(HYPRE::HYPRE PROPERTIES
    IMPORTED_LOCATION "${HYPRE_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${HYPRE_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES MPI::MPI_CXX)
endif()

# the OpenMP build of the same version
if(DEFINED ENV{MOVBED_PREFIX})
  set(_hypre_prefix "$ENV{MOVBED_PREFIX}")
else()
  set(_hypre_prefix /opt/movbed)
endif()
set(MOVBED_HYPRE_OPENMP_ROOT "${_hypre_prefix}/hypre-${HYPRE_VERSION}-openmp"
    CACHE PATH "prefix of scripts/build-hypre.sh's hypre with OpenMP")
set(HYPRE_OPENMP OFF)
set(_omp "${MOVBED_HYPRE_OPENMP_ROOT}")
if(HYPRE_FOUND AND EXISTS "${_omp}/.movbed-built" AND EXISTS "${_omp}/lib/libHYPRE_movbed_omp.a"
   AND EXISTS "${_omp}/include/movbed_omp_names.h")
  _movbed_hypre_version("${_omp}/include" _omp_version)
  if(_omp_version VERSION_EQUAL HYPRE_VERSION)
    set(HYPRE_OPENMP ON)
    set(HYPRE_OPENMP_NAMES "${_omp}/include/movbed_omp_names.h")
    if(NOT TARGET HYPRE::openmp)
      add_library(HYPRE::openmp STATIC IMPORTED)
      set_target_properties(HYPRE::openmp PROPERTIES
        IMPORTED_LOCATION "${_omp}/lib/libHYPRE_movbed_omp.a"
        INTERFACE_INCLUDE_DIRECTORIES "${_omp}/include"
        INTERFACE_LINK_LIBRARIES "MPI::MPI_CXX;OpenMP::OpenMP_CXX;m")
    endif()
  endif()
endif()

if(HYPRE_FOUND)
  if(HYPRE_OPENMP)
    message(STATUS "movbed: hypre ${HYPRE_VERSION}: Debian's (serial) for one thread, and the "
                   "OpenMP build in ${_omp} for `threads` > 1")
  else()
    message(WARNING "movbed: hypre ${HYPRE_VERSION} only without OpenMP (${HYPRE_LIBRARY}): the "
                    "pressure solve runs on one thread whatever the fluid's `threads` says. "
                    "scripts/build-hypre.sh builds it with OpenMP from Debian's source.")
  endif()
endif()
mark_as_advanced(HYPRE_INCLUDE_DIR HYPRE_LIBRARY MOVBED_HYPRE_OPENMP_ROOT)
