target_include_directories(orthodyn PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_sources(orthodyn PRIVATE
  src/primitives.cc
  src/spherical.cc)
