# Plugin tests: the registry, JointRegistry::LoadPlugin() and the example plugins (acme.screw,
# acme.linear_drag), each loaded from its built shared library by a path passed in as a compile
# definition.

# The example plugin lives in examples/; build it here too when the examples are switched off.
if(NOT TARGET acme_screw)
  add_subdirectory(${PROJECT_SOURCE_DIR}/examples/screw_plugin ${CMAKE_CURRENT_BINARY_DIR}/screw_plugin)
endif()
if(NOT TARGET acme_drag)
  add_subdirectory(${PROJECT_SOURCE_DIR}/examples/drag_plugin ${CMAKE_CURRENT_BINARY_DIR}/drag_plugin)
endif()

# Test plugins for the failure cases, all from one source (test_plugin.cc) built three ways, the way
# plugin authors build theirs (orthodyn_add_joint_plugin).
function(orthodyn_add_test_plugin name)
  orthodyn_add_joint_plugin(${name} test_plugin.cc)
  target_compile_definitions(${name} PRIVATE ${ARGN})
  orthodyn_set_warnings(${name})
endfunction()
# A shared library without the entry point.
orthodyn_add_test_plugin(orthodyn_test_plugin_no_entry ORTHODYN_TEST_PLUGIN_NO_ENTRY)
# An entry point compiled against another plugin interface version (the internal override that
# orthodyn/joints/plugin.h offers to its own tests only).
orthodyn_add_test_plugin(orthodyn_test_plugin_wrong_abi ORTHODYN_INTERNAL_TEST_PLUGIN_ABI_VERSION=999)
# An entry point whose registration fails half way (a type without a vendor prefix).
orthodyn_add_test_plugin(orthodyn_test_plugin_unprefixed ORTHODYN_TEST_PLUGIN_UNPREFIXED)

orthodyn_add_test(plugins_test SOURCES
  registry_test.cc
  plugin_loader_test.cc
  scene_plugin_test.cc
  scene_force_plugin_test.cc
  screw_joint_test.cc)
target_include_directories(plugins_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(plugins_test PRIVATE orthodyn::testing ${CMAKE_DL_LIBS})
target_compile_definitions(plugins_test PRIVATE
  ORTHODYN_TEST_SCREW_PLUGIN="$<TARGET_FILE:acme_screw>"
  ORTHODYN_TEST_DRAG_PLUGIN="$<TARGET_FILE:acme_drag>"
  ORTHODYN_TEST_PLUGIN_NO_ENTRY_PATH="$<TARGET_FILE:orthodyn_test_plugin_no_entry>"
  ORTHODYN_TEST_PLUGIN_WRONG_ABI_PATH="$<TARGET_FILE:orthodyn_test_plugin_wrong_abi>"
  ORTHODYN_TEST_PLUGIN_UNPREFIXED_PATH="$<TARGET_FILE:orthodyn_test_plugin_unprefixed>")
add_dependencies(plugins_test acme_screw acme_drag orthodyn_test_plugin_no_entry
                 orthodyn_test_plugin_wrong_abi orthodyn_test_plugin_unprefixed)
