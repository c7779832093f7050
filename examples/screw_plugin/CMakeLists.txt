# acme.screw: an example joint plugin, built as a MODULE library (dlopen only, never linked to) and
# loaded at run time by JointRegistry::LoadPlugin(). A plugin exports exactly one symbol,
# orthodyn_register_joints: hidden visibility hides our own code, and the linker version script
# hides the std:: template instantiations that libstdc++ would otherwise export. Copy both settings
# into a plugin built outside orthodyn.
add_library(acme_screw MODULE screw_joint.cc)
target_link_libraries(acme_screw PRIVATE orthodyn::orthodyn)
set_target_properties(acme_screw PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
if(UNIX AND NOT APPLE)
  target_link_options(acme_screw PRIVATE
    "LINKER:--version-script=${CMAKE_CURRENT_SOURCE_DIR}/plugin_exports.map")
  set_property(TARGET acme_screw APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/plugin_exports.map)
endif()
orthodyn_set_warnings(acme_screw)

# A nut on a vertical lead screw, falling and spinning under gravity.
add_executable(orthodyn-screw-demo screw_demo.cc)
target_link_libraries(orthodyn-screw-demo PRIVATE orthodyn::orthodyn)
target_compile_definitions(orthodyn-screw-demo PRIVATE
  ORTHODYN_SCREW_PLUGIN_PATH="$<TARGET_FILE:acme_screw>")
add_dependencies(orthodyn-screw-demo acme_screw)
orthodyn_set_warnings(orthodyn-screw-demo)
