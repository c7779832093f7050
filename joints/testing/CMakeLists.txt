# orthodyn::testing: the finite-difference joint conformance suite (orthodyn/testing/
# joint_conformance.h), header-only, for the built-ins' tests and for plugin authors' own. An
# INTERFACE target with its own include directory: it needs GoogleTest, which the library itself
# must not see, so no room's sources can include it.
add_library(orthodyn_testing INTERFACE)
add_library(orthodyn::testing ALIAS orthodyn_testing)
set_target_properties(orthodyn_testing PROPERTIES EXPORT_NAME testing)
target_include_directories(orthodyn_testing INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(orthodyn_testing INTERFACE orthodyn::orthodyn GTest::gtest)

# Its own export set, loaded by orthodynConfig.cmake only where GoogleTest is found, so that users
# of the library alone need no GoogleTest.
install(TARGETS orthodyn_testing EXPORT orthodynTestingTargets)
install(DIRECTORY include/orthodyn DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT orthodynTestingTargets NAMESPACE orthodyn::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/orthodyn)
