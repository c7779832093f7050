orthodyn_add_test(io_test SOURCES
  urdf_loader_test.cc
  urdf_inertial_test.cc
  urdf_coordinates_test.cc
  mimic_joint_test.cc
  robot_test.cc
  robot_queries_test.cc
  driven_arms_test.cc
  ${PROJECT_SOURCE_DIR}/tests/testing/joint_space_reference.cc)
# The shared robots sit beside the repository (CI has shared/ next to it); tests that need them
# skip with a message when the folder is missing.
target_compile_definitions(io_test PRIVATE
  ORTHODYN_SHARED_ROBOTS_DIR="${PROJECT_SOURCE_DIR}/../shared/robots")
# The acceptance test builds its joint-space reference from urdfdom's data structures directly,
# independently of the loader.
target_link_libraries(io_test PRIVATE urdfdom::urdfdom_model)
