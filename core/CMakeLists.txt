target_include_directories(orthodyn PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_sources(orthodyn PRIVATE
  src/body.cc
  src/error.cc
  src/force_element.cc
  src/invariants.cc
  src/joint.cc
  src/joint_spec.cc
  src/joint_space.cc
  src/joint_force_elements.cc
  src/math.cc
  src/model.cc
  src/state.cc)
