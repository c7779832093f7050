target_include_directories(orthodyn PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_sources(orthodyn PRIVATE
  src/check_sizes.cc
  src/cholmod_solver.cc
  src/forward_dynamics.cc
  src/joint_inputs.cc
  src/joint_reactions.cc
  src/kkt_structure.cc
  src/rattle.cc
  src/tangent_kkt_augmented.cc
  src/tangent_kkt_diagnosis.cc
  src/tangent_kkt_schur.cc
  src/tangent_kkt_solver.cc
  src/workspace.cc)
