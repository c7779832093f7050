find_package(benchmark REQUIRED)
add_executable(orthodyn-bench orthodyn_bench.cc robot_bench.cc batch_bench.cc memory_bench.cc)
target_link_libraries(orthodyn-bench PRIVATE orthodyn::orthodyn benchmark::benchmark)
target_include_directories(orthodyn-bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
# Robot/* benchmarks run every URDF found in these folders; a missing folder adds none.
target_compile_definitions(orthodyn-bench PRIVATE
  ORTHODYN_SHARED_ROBOTS_DIR="${PROJECT_SOURCE_DIR}/../shared/robots"
  ORTHODYN_BUNDLED_ROBOTS_DIR="${PROJECT_SOURCE_DIR}/examples/arm")
orthodyn_set_warnings(orthodyn-bench)
