#pragma once

// The solvers' own buffers inside a Workspace: not part of the API, so that the integrators can
// change what they keep between calls without changing what users see (Workspace's outputs).

#include <Eigen/Core>
#include <memory>

#include "orthodyn/solvers/joint_inputs.h"
#include "orthodyn/solvers/kkt_structure.h"
#include "orthodyn/solvers/tangent_kkt_solver.h"
#include "step_extrapolation.h"

namespace orthodyn {

class Model;
struct State;
class Workspace;

namespace internal {

/// Sized from the Model once; every stepping function reuses it and allocates nothing.
struct SolverScratch {
  SolverScratch(const Model& model, std::shared_ptr<const KktStructure> structure,
                SchurFactorization factorization);

  Eigen::VectorXd f;           ///< (12 nb) generalized force of the force elements
  Eigen::VectorXd rhs;         ///< (12 nb) first block of a KKT right-hand side
  Eigen::VectorXd s_orth;      ///< (6 nb) orthonormality rows of a right-hand side
  Eigen::VectorXd s_joint;     ///< (joint rows) joint rows of a right-hand side
  Eigen::VectorXd phi_orth;    ///< (6 nb) orthonormality residual
  Eigen::VectorXd phi_joint;   ///< (joint rows) joint residual
  Eigen::VectorXd u, du;       ///< (12 nb) velocity unknowns of an integrator
  Eigen::VectorXd x_trial;     ///< (12 nb) a trial configuration
  Eigen::VectorXd x_factored;  ///< (12 nb) where the current factor was computed
  Eigen::VectorXd phi_floor;   ///< (joint rows) round-off floor of each joint row of Φ

  /// RATTLE's predictor of its constraint right-hand sides (rattle.h): the history of the
  /// orthonormality and joint rows' corrections. Sized by Rattle alone.
  StepExtrapolation orth_corrections, joint_corrections;

  JointInputs inputs;
  TangentKktSolver kkt;
};

/// The acceleration-level right-hand sides at (x, ẋ): s_orth = −2 ṙ_kᵀ ṙ_l per body, s_joint = γ,
/// into the scratch. `scratch->inputs` must be bound to the state.
void CalcGamma(const Model& model, const State& state, SolverScratch* scratch);

}  // namespace internal
}  // namespace orthodyn
