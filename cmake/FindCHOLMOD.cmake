# FindCHOLMOD
# -----------
# Finds SuiteSparse's CHOLMOD and creates the imported target SuiteSparse::CHOLMOD.
#
# SuiteSparse 7 and later ship a CMake package config; Debian 12's SuiteSparse 5.12 does not, so this
# module first asks for the config and otherwise finds cholmod.h and the libraries CHOLMOD needs
# (cholmod amd camd colamd ccolamd suitesparseconfig) by hand.
#
# Result variables: CHOLMOD_FOUND, CHOLMOD_VERSION, CHOLMOD_INCLUDE_DIR, CHOLMOD_LIBRARIES.

if(TARGET SuiteSparse::CHOLMOD)
  set(CHOLMOD_FOUND TRUE)
  return()
endif()

find_package(CHOLMOD CONFIG QUIET NO_MODULE)
if(CHOLMOD_FOUND AND TARGET SuiteSparse::CHOLMOD)
  return()
endif()

find_path(CHOLMOD_INCLUDE_DIR NAMES cholmod.h PATH_SUFFIXES suitesparse)
find_library(CHOLMOD_LIBRARY NAMES cholmod)
set(_cholmod_deps amd camd colamd ccolamd suitesparseconfig)
set(_cholmod_dep_libraries)
foreach(_dep IN LISTS _cholmod_deps)
  find_library(CHOLMOD_${_dep}_LIBRARY NAMES ${_dep})
  mark_as_advanced(CHOLMOD_${_dep}_LIBRARY)
  if(CHOLMOD_${_dep}_LIBRARY)
    list(APPEND _cholmod_dep_libraries ${CHOLMOD_${_dep}_LIBRARY})
  else()
    set(CHOLMOD_LIBRARY CHOLMOD_LIBRARY-NOTFOUND)
  endif()
endforeach()

if(CHOLMOD_INCLUDE_DIR AND EXISTS "${CHOLMOD_INCLUDE_DIR}/cholmod_core.h")
  file(STRINGS "${CHOLMOD_INCLUDE_DIR}/cholmod_core.h" _cholmod_version_lines
       REGEX "#define CHOLMOD_(MAIN|SUB|SUBSUB)_VERSION[ \t]+[0-9]+")
  foreach(_part MAIN SUB SUBSUB)
    string(REGEX REPLACE ".*#define CHOLMOD_${_part}_VERSION[ \t]+([0-9]+).*" "\\1"
           _cholmod_${_part} "${_cholmod_version_lines}")
  endforeach()
  set(CHOLMOD_VERSION "${_cholmod_MAIN}.${_cholmod_SUB}.${_cholmod_SUBSUB}")
endif()

include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(CHOLMOD
  REQUIRED_VARS CHOLMOD_LIBRARY CHOLMOD_INCLUDE_DIR
  VERSION_VAR CHOLMOD_VERSION
  REASON_FAILURE_MESSAGE "On Debian or Ubuntu: apt-get install libsuitesparse-dev")
mark_as_advanced(CHOLMOD_INCLUDE_DIR CHOLMOD_LIBRARY)

if(CHOLMOD_FOUND)
  set(CHOLMOD_LIBRARIES ${CHOLMOD_LIBRARY} ${_cholmod_dep_libraries})
  add_library(SuiteSparse::CHOLMOD UNKNOWN IMPORTED)
  set_target_properties(SuiteSparse::CHOLMOD PROPERTIES
    IMPORTED_LOCATION "${CHOLMOD_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${CHOLMOD_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "${_cholmod_dep_libraries}")
endif()
