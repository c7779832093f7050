# orthodyn-urdf-fuzzer (libFuzzer) and the ctest test fuzz.urdf_loader, which runs it on 60000
# inputs from a fixed seed, on a fresh corpus seeded with the shared robots and seeds/. Entered only with ORTHODYN_BUILD_FUZZER,
# which also compiles every target with -fsanitize=fuzzer-no-link,address,undefined (top level).
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR
    "ORTHODYN_BUILD_FUZZER needs Clang, whose libFuzzer it links, but the C++ compiler is "
    "${CMAKE_CXX_COMPILER_ID} (${CMAKE_CXX_COMPILER}). Use the preset (cmake --workflow --preset "
    "fuzz) or configure a fresh build directory with -DCMAKE_CXX_COMPILER=clang++.")
endif()

add_executable(orthodyn-urdf-fuzzer urdf_loader_fuzzer.cc)
target_link_libraries(orthodyn-urdf-fuzzer PRIVATE orthodyn::orthodyn)
# Only the fuzzer links libFuzzer and its main(); the library carries the coverage counters.
target_link_options(orthodyn-urdf-fuzzer PRIVATE -fsanitize=fuzzer)
orthodyn_set_warnings(orthodyn-urdf-fuzzer)

# The shared robots sit beside the repository, as for tests/io; run_fuzzer.cmake falls back to
# seeds/ alone when they are missing.
add_test(NAME fuzz.urdf_loader
  COMMAND ${CMAKE_COMMAND}
    -DFUZZER=$<TARGET_FILE:orthodyn-urdf-fuzzer>
    -DSEED_DIR=${CMAKE_CURRENT_SOURCE_DIR}/seeds
    -DSHARED_ROBOTS=${PROJECT_SOURCE_DIR}/../shared/robots
    -DDICT=${CMAKE_CURRENT_SOURCE_DIR}/urdf.dict
    -DCORPUS=${CMAKE_CURRENT_BINARY_DIR}/corpus
    -DARTIFACTS=${CMAKE_CURRENT_BINARY_DIR}/artifacts
    -DSEED=1
    -DRUNS=60000
    -DMAX_TOTAL_TIME=120
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.cmake)
# A fixed seed and number of inputs: a bounded run (a minute at CI's speed, capped at two) that
# explores about the same inputs each time; not bit for bit, since libFuzzer's coverage feedback
# varies by a few edges between runs of one corpus. Exploration runs with a random seed for longer
# (run_fuzzer.cmake's header).
set_tests_properties(fuzz.urdf_loader PROPERTIES TIMEOUT 300 LABELS fuzz)
