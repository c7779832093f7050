# solvers/: the KKT system, CHOLMOD and RATTLE; sees core, joints and itself. CHOLMOD stays
# private: no public header includes cholmod.h.
orthodyn_add_room(solvers DEPENDS joints SOURCES
  src/batch.cc
  src/block_tree_cholesky.cc
  src/check_sizes.cc
  src/cholmod_solver.cc
  src/constraint_hessian.cc
  src/dopri5.cc
  src/simplicial_cholesky.cc
  src/forward_dynamics.cc
  src/generalized_alpha.cc
  src/joint_inputs.cc
  src/joint_reactions.cc
  src/integrator.cc
  src/kkt_structure.cc
  src/make_integrator.cc
  src/manifold_projection.cc
  src/rattle.cc
  src/step_extrapolation.cc
  src/redundant_rows.cc
  src/tangent_kkt_augmented.cc
  src/tangent_kkt_diagnosis.cc
  src/tangent_kkt_redundancy.cc
  src/tangent_kkt_schur.cc
  src/tangent_kkt_solver.cc
  src/workspace.cc)
# std::thread for the batch runs (src/batch.cc).
find_package(Threads REQUIRED)
target_link_libraries(orthodyn_solvers PRIVATE SuiteSparse::CHOLMOD Threads::Threads)
