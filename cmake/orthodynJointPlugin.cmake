# orthodyn_add_joint_plugin(<name> <source>...)
#
# A joint plugin (DESIGN §7): a MODULE library, loaded with JointRegistry::LoadPlugin() and never
# linked to, that exports exactly one symbol, orthodyn_register_joints. Hidden visibility hides
# the plugin's own code; the linker version script (orthodyn_plugin_exports.map, next to this
# file) also hides the std:: template instantiations that libstdc++'s default-visibility namespace
# std would otherwise export, so that two plugins never bind to each other's copies.
#
# Shipped in orthodyn's package: find_package(orthodyn CONFIG) makes the function available.

function(orthodyn_add_joint_plugin name)
  if(NOT ARGN)
    message(FATAL_ERROR "orthodyn_add_joint_plugin(${name}): no source files given")
  endif()
  add_library(${name} MODULE ${ARGN})
  target_link_libraries(${name} PRIVATE orthodyn::orthodyn)
  set_target_properties(${name} PROPERTIES CXX_VISIBILITY_PRESET hidden
                                           VISIBILITY_INLINES_HIDDEN ON)
  if(UNIX AND NOT APPLE)
    set(map ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/orthodyn_plugin_exports.map)
    target_link_options(${name} PRIVATE "LINKER:--version-script=${map}")
    set_property(TARGET ${name} APPEND PROPERTY LINK_DEPENDS ${map})
  endif()
endfunction()
