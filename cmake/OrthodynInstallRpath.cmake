# orthodyn_set_install_rpath(<target>...): an installed executable finds the installed liborthodyn
# next to it, relative to itself, so that <prefix>/bin/<exe> runs from any prefix without
# LD_LIBRARY_PATH (the build tree's RPATH is CMake's absolute one and is replaced on install).
function(orthodyn_set_install_rpath)
  if(APPLE)
    set(origin @loader_path)
  else()
    set(origin $ORIGIN)
  endif()
  file(RELATIVE_PATH bin_to_lib ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR})
  foreach(target IN LISTS ARGN)
    set_target_properties(${target} PROPERTIES INSTALL_RPATH "${origin}/${bin_to_lib}")
  endforeach()
endfunction()
