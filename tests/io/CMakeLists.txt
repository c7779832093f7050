orthodyn_add_test(io_test SOURCES
  urdf_loader_test.cc
  urdf_inertial_test.cc
  urdf_coordinates_test.cc
  mimic_joint_test.cc
  robot_test.cc
  robot_queries_test.cc
  driven_arms_test.cc
  scene_test.cc
  scene_reference_test.cc
  ${PROJECT_SOURCE_DIR}/tests/testing/joint_space_reference.cc)
# Unity build: these each define their own Registry() (and some their own kGravity, Robot, Load,
# Compose) in an anonymous namespace, so only mimic_joint_test.cc joins the unity source.
set_source_files_properties(urdf_loader_test.cc robot_test.cc scene_test.cc scene_reference_test.cc PROPERTIES
                            SKIP_UNITY_BUILD_INCLUSION ON)
# The acceptance test builds its joint-space reference from urdfdom's data structures directly,
# independently of the loader.
target_link_libraries(io_test PRIVATE urdfdom::urdfdom_model)
