# core/: sees its own headers, the generated orthodyn/export.h, Eigen and fmt, nothing else.
orthodyn_add_room(core SOURCES
  src/body.cc
  src/compliant_rows.cc
  src/error.cc
  src/force_element.cc
  src/force_element_spec.cc
  src/invariants.cc
  src/jacobi_elliptic.cc
  src/joint.cc
  src/joint_spec.cc
  src/joint_space.cc
  src/joint_force_elements.cc
  src/math.cc
  src/model.cc
  src/simple_pendulum.cc
  src/state.cc
  src/symmetric_body.cc
  src/torque_free_body.cc)
target_include_directories(orthodyn_core PUBLIC $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>)
target_link_libraries(orthodyn_core PUBLIC Eigen3::Eigen fmt::fmt)
