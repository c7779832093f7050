# The independent joint-space reference (tests/testing/joint_space_reference.*) and its self-tests.
orthodyn_add_test(reference_test SOURCES joint_space_reference_test.cc ${PROJECT_SOURCE_DIR}/tests/testing/joint_space_reference.cc)
target_include_directories(reference_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
