# An out-of-tree project that uses an installed orthodyn the way a user would (tests/consumer).
cmake_minimum_required(VERSION 3.25)
project(orthodyn_consumer LANGUAGES CXX)

find_package(orthodyn CONFIG REQUIRED)

add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE orthodyn::orthodyn)

enable_testing()
add_test(NAME consumer COMMAND consumer)
