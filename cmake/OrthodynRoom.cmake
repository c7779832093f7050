# orthodyn_add_room(<room> SOURCES <file>... [DEPENDS <room>...])
#
# One room of the library (core, joints, solvers, io): an OBJECT library orthodyn_<room> whose
# objects all go into the one shared library `orthodyn`. A room sees its own include/ and those of
# the rooms it DEPENDS on (and, through them, theirs), nothing else, so core <- joints <- solvers <-
# io is the only direction an #include can take: a header of a later room is not on the include
# path and the compile fails.
#
# OBJECT rather than static libraries: a static archive linked into a shared library contributes
# only the members something references, so an exported class that nothing inside liborthodyn
# calls (a joint only plugins and users construct) would silently drop out without
# --whole-archive; object files all go in.
function(orthodyn_add_room room)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS" ${ARGN})
  set(target orthodyn_${room})
  add_library(${target} OBJECT ${ARG_SOURCES})
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
  foreach(dep IN LISTS ARG_DEPENDS)
    target_link_libraries(${target} PUBLIC orthodyn_${dep})
  endforeach()
  # The objects are compiled for the shared library, so ORTHODYN_EXPORT must mean "export" here as
  # it does for orthodyn's own sources (CMake defines <target>_EXPORTS only for those), and they
  # need -fPIC (implied for a SHARED target's sources, not for an OBJECT library's).
  target_compile_definitions(${target} PRIVATE orthodyn_EXPORTS)
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  orthodyn_set_warnings(${target})
  orthodyn_precompile_eigen(${target})

  # Linked directly, so the objects go into liborthodyn (an object library's objects reach only
  # targets that link it directly). PRIVATE: the rooms' link dependencies (CHOLMOD, urdfdom, dl)
  # stay out of orthodyn's interface; its consumers see the rooms' headers through the include
  # directory below.
  target_link_libraries(orthodyn PRIVATE ${target})
  target_include_directories(orthodyn PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/include/orthodyn)
    install(DIRECTORY include/orthodyn DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  endif()
endfunction()
