# GoogleTest is found at the top level (it also makes orthodyn::testing).
include(GoogleTest)

# orthodyn_add_test(<name> SOURCES ...): one executable per test file, mirroring the library layout;
# every TEST in it becomes its own ctest entry. Every test executable knows where the shared robots
# are (testing/shared_robots.h), and the same definitions everywhere let the tests share one PCH.
function(orthodyn_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE orthodyn::orthodyn GTest::gtest GTest::gmock GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE
    ORTHODYN_SHARED_ROBOTS_DIR="${PROJECT_SOURCE_DIR}/../shared/robots")
  orthodyn_set_warnings(${name})
  orthodyn_precompile_test_headers(${name})
  if(ORTHODYN_UNITY_BUILD)
    set_target_properties(${name} PROPERTIES UNITY_BUILD ON)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

orthodyn_add_test(core_test SOURCES
  core/body_test.cc
  core/state_test.cc
  core/invariants_test.cc
  core/model_test.cc
  core/joint_spec_test.cc
  core/joint_space_test.cc
  core/jacobi_elliptic_test.cc
  core/simple_pendulum_test.cc)
orthodyn_add_test(solvers_test SOURCES
  solvers/tangent_kkt_solver_test.cc
  solvers/forward_dynamics_test.cc
  solvers/rattle_test.cc
  solvers/schur_factorization_test.cc
  solvers/leave_out_test.cc
  solvers/cholmod_solver_test.cc
  solvers/batch_test.cc
  solvers/compliant_rows_test.cc
  solvers/step_rejection_test.cc
  solvers/error_control_test.cc
  solvers/generalized_alpha_test.cc
  solvers/dopri5_test.cc
  solvers/particle_test.cc
  solvers/initial_projection_test.cc
  solvers/step_extrapolation_test.cc
  # an internal class, tested on its own: compiled in, since the library does not export it
  ${PROJECT_SOURCE_DIR}/solvers/src/step_extrapolation.cc)
target_include_directories(solvers_test PRIVATE ${PROJECT_SOURCE_DIR}/solvers/src)
orthodyn_add_test(integration_test SOURCES
  integration/symmetric_top_test.cc
  integration/free_body_test.cc)

# The installed-package test builds a second project against the install (≈ 4 min under the
# sanitizers, for code the sanitized suite already runs); the release workflow runs it.
if(ORTHODYN_SANITIZE)
  message(STATUS "orthodyn: the installed-package consumer test runs in the release workflow, not "
                 "under the sanitizers")
else()
  add_subdirectory(consumer)
endif()

# Test folders that own their CMakeLists.txt.
foreach(dir articulated cli io joints plugins reference)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# Replaces the global operator new, so it must be an executable of its own.
orthodyn_add_test(allocation_test SOURCES solvers/allocation_test.cc)
target_compile_definitions(allocation_test PRIVATE
  ORTHODYN_BUNDLED_ARM="${PROJECT_SOURCE_DIR}/examples/arm/orthodyn_arm6.urdf")
# Its replacement operator new allocates with malloc, so free is the matching release; GCC (at -O1,
# the sanitize preset) inlines the replacement delete into callers of new and cannot see that.
target_compile_options(allocation_test PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-mismatched-new-delete>)

# The benchmark scenes of examples/scenes with their references (issue 11): each loads, starts on
# its constraints, and meets the accuracy its reference promises at a setting cheap enough for CI.
orthodyn_add_test(benchmark_scenes_test SOURCES integration/benchmark_scenes_test.cc)
target_compile_definitions(benchmark_scenes_test PRIVATE
  ORTHODYN_EXAMPLE_SCENES="${PROJECT_SOURCE_DIR}/examples/scenes")
