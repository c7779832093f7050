# The installed package, consumed the way a user would: install this build into a prefix, then
# configure, build and test tests/consumer/project against it with find_package(orthodyn CONFIG):
# the library, and a joint plugin built with the package's orthodyn_add_joint_plugin() that passes
# the package's conformance suite (orthodyn::testing).

set(_consumer_prefix ${CMAKE_CURRENT_BINARY_DIR}/prefix)

add_test(NAME consumer.install
         COMMAND ${CMAKE_COMMAND} --install ${PROJECT_BINARY_DIR} --prefix ${_consumer_prefix})
set_tests_properties(consumer.install PROPERTIES FIXTURES_SETUP orthodyn_installed)

# Same compiler and, under ORTHODYN_SANITIZE, the sanitizers: the installed library needs their
# runtimes at link time.
set(_consumer_options
    -DCMAKE_PREFIX_PATH=${_consumer_prefix}
    -DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE}
    -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}
    -DORTHODYN_CONSUMER_PLUGIN_SOURCE=${PROJECT_SOURCE_DIR}/examples/screw_plugin/screw_joint.cc)
if(ORTHODYN_SANITIZE)
  list(APPEND _consumer_options
       -DCMAKE_CXX_FLAGS=-fsanitize=address,undefined
       -DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined
       -DCMAKE_MODULE_LINKER_FLAGS=-fsanitize=address,undefined)
endif()

add_test(NAME consumer.build_and_run
         COMMAND ${CMAKE_CTEST_COMMAND}
                 --build-and-test ${CMAKE_CURRENT_SOURCE_DIR}/project
                                  ${CMAKE_CURRENT_BINARY_DIR}/build
                 --build-generator ${CMAKE_GENERATOR}
                 --build-makeprogram ${CMAKE_MAKE_PROGRAM}
                 --build-options ${_consumer_options}
                 --test-command ${CMAKE_CTEST_COMMAND} --output-on-failure)
set_tests_properties(consumer.build_and_run PROPERTIES FIXTURES_REQUIRED orthodyn_installed)
