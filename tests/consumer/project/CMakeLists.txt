# An out-of-tree project that uses an installed orthodyn the way a user would (tests/consumer).
cmake_minimum_required(VERSION 3.25)
project(orthodyn_consumer LANGUAGES CXX)

# The package must leave the consumer's module path as it found it.
set(CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake-modules-of-the-consumer)
set(_module_path_before "${CMAKE_MODULE_PATH}")
find_package(orthodyn CONFIG REQUIRED COMPONENTS testing)
if(NOT CMAKE_MODULE_PATH STREQUAL _module_path_before)
  message(FATAL_ERROR "find_package(orthodyn) changed CMAKE_MODULE_PATH from "
                      "'${_module_path_before}' to '${CMAKE_MODULE_PATH}'")
endif()
find_package(GTest REQUIRED)

add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE orthodyn::orthodyn)

# Robotics code: M(q), inverse dynamics and a link Jacobian of a URDF robot.
add_executable(robot_queries robot_queries.cc)
target_link_libraries(robot_queries PRIVATE orthodyn::orthodyn)

enable_testing()
add_test(NAME consumer COMMAND consumer)
add_test(NAME robot_queries COMMAND robot_queries)

# A plugin author's project: a joint plugin (the example acme.screw source, passed in by the parent
# build as ORTHODYN_CONSUMER_PLUGIN_SOURCE) built with the package's orthodyn_add_joint_plugin(),
# and its conformance test through orthodyn::testing.
if(NOT ORTHODYN_CONSUMER_PLUGIN_SOURCE)
  message(FATAL_ERROR "-DORTHODYN_CONSUMER_PLUGIN_SOURCE=<a joint plugin's .cc> is required")
endif()
orthodyn_add_joint_plugin(consumer_screw ${ORTHODYN_CONSUMER_PLUGIN_SOURCE})

add_executable(plugin_conformance_test plugin_conformance_test.cc)
target_link_libraries(plugin_conformance_test PRIVATE orthodyn::testing GTest::gtest_main)
target_compile_definitions(plugin_conformance_test PRIVATE
  ORTHODYN_CONSUMER_PLUGIN_PATH="$<TARGET_FILE:consumer_screw>")
add_dependencies(plugin_conformance_test consumer_screw)
add_test(NAME plugin_conformance COMMAND plugin_conformance_test)
