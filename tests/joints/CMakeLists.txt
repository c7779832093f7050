orthodyn_add_test(joints_test SOURCES
  primitives_test.cc
  framed_joint_test.cc
  builtin_joints_test.cc
  joint_conformance_test.cc
  one_axis_joints_test.cc)
# "testing/..." and "joints/..." helpers are included relative to tests/.
target_include_directories(joints_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(joints_test PRIVATE orthodyn::testing)
