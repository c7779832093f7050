#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "orthodyn/core/types.h"
#include "orthodyn/export.h"
#include "orthodyn/solvers/joint_inputs.h"
#include "orthodyn/solvers/kkt_structure.h"
#include "orthodyn/solvers/tangent_kkt_solver.h"

namespace orthodyn {

class Model;
struct State;

/// Optional outputs, computed only when asked for (DESIGN §6).
struct WorkspaceOptions {
  /// Recover the orthonormality multipliers Λ (one symmetric 3×3 per body) in forward dynamics.
  bool compute_lambda = false;
};

/// Every buffer one simulation needs, sized from the Model at construction, which also runs the
/// symbolic analysis of the shared KktStructure. Stepping allocates nothing. Not thread-safe; make
/// one per thread. The Model must outlive it.
class ORTHODYN_EXPORT Workspace {
 public:
  explicit Workspace(const Model& model, WorkspaceOptions options = {});
  Workspace(const Model& model, std::shared_ptr<const KktStructure> structure,
            WorkspaceOptions options = {});

  const Model& model() const { return *model_; }
  const WorkspaceOptions& options() const { return options_; }
  /// @throws std::logic_error if this Workspace was built for another Model.
  void CheckBelongsTo(const Model& model) const;

  // Acceleration stage (forward dynamics) outputs.
  Eigen::VectorXd xddot;     ///< (12 nb) ẍ
  Eigen::VectorXd mu;        ///< (joint rows) joint multipliers: joint force on the bodies = Gᵀμ
  std::vector<Mat3> Lambda;  ///< (nb) orthonormality multipliers, if options().compute_lambda

  // Scratch, by use.
  Eigen::VectorXd f;           ///< (12 nb) generalized force of the force elements
  Eigen::VectorXd rhs;         ///< (12 nb) first block of a KKT right-hand side
  Eigen::VectorXd s_orth;      ///< (6 nb) orthonormality rows of a right-hand side
  Eigen::VectorXd s_joint;     ///< (joint rows) joint rows of a right-hand side
  Eigen::VectorXd phi_orth;    ///< (6 nb) orthonormality residual
  Eigen::VectorXd phi_joint;   ///< (joint rows) joint residual
  Eigen::VectorXd u, du;       ///< (12 nb) velocity unknowns of an integrator
  Eigen::VectorXd x_trial;     ///< (12 nb) a trial configuration
  Eigen::VectorXd x_factored;  ///< (12 nb) where the current factor was computed

  JointInputs inputs;
  TangentKktSolver kkt;

 private:
  const Model* model_;
  WorkspaceOptions options_;
};

}  // namespace orthodyn
