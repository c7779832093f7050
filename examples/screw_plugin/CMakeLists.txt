# acme.screw: an example joint plugin, built as a MODULE library (dlopen only, never linked to) and
# loaded at run time by JointRegistry::LoadPlugin(). orthodyn_add_joint_plugin()
# (cmake/orthodynJointPlugin.cmake, shipped in the package) makes it export exactly one symbol,
# orthodyn_register_joints; a plugin built outside orthodyn calls it after find_package(orthodyn).
orthodyn_add_joint_plugin(acme_screw screw_joint.cc)
orthodyn_set_warnings(acme_screw)

# A nut on a vertical lead screw, falling and spinning under gravity.
add_executable(orthodyn-screw-demo screw_demo.cc)
target_link_libraries(orthodyn-screw-demo PRIVATE orthodyn::orthodyn)
target_compile_definitions(orthodyn-screw-demo PRIVATE
  ORTHODYN_SCREW_PLUGIN_PATH="$<TARGET_FILE:acme_screw>")
add_dependencies(orthodyn-screw-demo acme_screw)
orthodyn_set_warnings(orthodyn-screw-demo)
