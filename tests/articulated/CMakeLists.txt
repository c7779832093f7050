orthodyn_add_test(articulated_test SOURCES
  random_chain_test.cc
  four_bar_test.cc
  pendulum_test.cc
  joint_reactions_test.cc
  joint_force_elements_test.cc
  continuous_angles_test.cc
  ${PROJECT_SOURCE_DIR}/tests/testing/joint_space_reference.cc)
# Unity build: each of these defines its own kGravity in an anonymous namespace.
set_source_files_properties(joint_reactions_test.cc PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
