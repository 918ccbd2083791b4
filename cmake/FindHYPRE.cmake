# FindHYPRE: hypre's Struct interface, which ships neither a CMake config nor pkg-config.
# Searched first in MOVBED_HYPRE_ROOT, then in scripts/build-hypre.sh's OpenMP build
# (${MOVBED_PREFIX}/hypre-<version>-openmp, /opt/movbed by default), then in the system paths
# (Debian's libhypre-dev: headers in /usr/include/hypre, built without OpenMP).
# Provides the imported target HYPRE::HYPRE, HYPRE_VERSION and HYPRE_OPENMP (ON when hypre's
# own loops are threaded).
set(MOVBED_HYPRE_ROOT "" CACHE PATH "hypre install prefix (default: scripts/build-hypre.sh's)")
if(DEFINED ENV{MOVBED_PREFIX})
  set(_hypre_prefix "$ENV{MOVBED_PREFIX}")
else()
  set(_hypre_prefix /opt/movbed)
endif()
file(GLOB _hypre_openmp_roots "${_hypre_prefix}/hypre-*-openmp")
find_path(HYPRE_INCLUDE_DIR NAMES HYPRE_struct_ls.h
          HINTS ${MOVBED_HYPRE_ROOT} ${_hypre_openmp_roots} PATH_SUFFIXES include hypre)
# the library next to the headers: both hypre builds name it libHYPRE-<version>.so
get_filename_component(_hypre_root "${HYPRE_INCLUDE_DIR}" DIRECTORY)
find_library(HYPRE_LIBRARY NAMES HYPRE HINTS "${_hypre_root}/lib" NO_DEFAULT_PATH)
find_library(HYPRE_LIBRARY NAMES HYPRE)

set(HYPRE_OPENMP OFF)
if(HYPRE_INCLUDE_DIR AND EXISTS "${HYPRE_INCLUDE_DIR}/HYPRE_config.h")
  file(STRINGS "${HYPRE_INCLUDE_DIR}/HYPRE_config.h" _hypre_version_line
       REGEX "define HYPRE_RELEASE_VERSION")
  string(REGEX MATCH "[0-9]+\\.[0-9]+\\.[0-9]+" HYPRE_VERSION "${_hypre_version_line}")
  file(STRINGS "${HYPRE_INCLUDE_DIR}/HYPRE_config.h" _hypre_openmp_line
       REGEX "^#define HYPRE_USING_OPENMP 1")
  if(_hypre_openmp_line)
    set(HYPRE_OPENMP ON)
  endif()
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
  if(HYPRE_OPENMP)
    message(STATUS "movbed: hypre ${HYPRE_VERSION} with OpenMP (${HYPRE_LIBRARY}): the pressure "
                   "solve runs on the fluid's `threads`")
  else()
    message(WARNING "movbed: hypre ${HYPRE_VERSION} without OpenMP (${HYPRE_LIBRARY}): the "
                    "pressure solve runs on one thread whatever the fluid's `threads` says. "
                    "scripts/build-hypre.sh builds it with OpenMP from Debian's source.")
  endif()
endif()
mark_as_advanced(HYPRE_INCLUDE_DIR HYPRE_LIBRARY)
