#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "orthodyn/core/types.h"
#include "orthodyn/export.h"
#include "orthodyn/solvers/kkt_structure.h"
#include "orthodyn/solvers/tangent_kkt_solver.h"

namespace orthodyn {

class Model;
struct State;
namespace internal {
struct SolverScratch;
}  // namespace internal

/// Optional outputs, computed only when asked for (DESIGN §6).
struct WorkspaceOptions {
  /// Recover the orthonormality multipliers Λ (one symmetric 3×3 per body) in forward dynamics.
  bool compute_lambda = false;
  /// Which factorization serves the joint rows' Schur complement (tangent_kkt_solver.h).
  SchurFactorization schur_factorization = SchurFactorization::kAuto;
  /// Append the compliant force elements' rows to the joint rows (Model::row_group), for an
  /// integrator that solves for their forces (Rattle sets it when the model has such elements).
  /// Forward dynamics evaluates those forces explicitly and needs no such rows.
  bool compliant_rows = false;
  /// The states come from joint coordinates (Robot): every R is a product of a few rotations and
  /// orthonormal to round-off, so where ‖RᵀR − I‖ is at round-off the solver takes the body's
  /// constant tangent inertia and its factor, formed once at set-up, instead of forming them at
  /// R̄ (TangentKktSolver::UseConstantTangentInertiaAtRotations). An integrator that carries X from
  /// step to step keeps the default: the constant's O(‖RᵀR − I‖) bias then accumulates (RATTLE on
  /// a free brick, 10⁶ steps of 0.01 s: energy drift 1.1e-9 with it, 6.9e-11 without).
  bool rotations_from_joint_coordinates = false;
};

/// Every buffer one simulation needs, sized from the Model at construction, which also runs the
/// symbolic analysis of the shared KktStructure. Stepping allocates nothing. Not thread-safe; make
/// one per thread. The Model must outlive it.
class ORTHODYN_EXPORT Workspace {
 public:
  explicit Workspace(const Model& model, WorkspaceOptions options = {});
  Workspace(const Model& model, std::shared_ptr<const KktStructure> structure,
            WorkspaceOptions options = {});
  ~Workspace();
  Workspace(const Workspace&) = delete;
  Workspace& operator=(const Workspace&) = delete;

  const Model& model() const { return *model_; }
  const WorkspaceOptions& options() const { return options_; }
  /// @throws std::logic_error if this Workspace was built for another Model.
  void CheckBelongsTo(const Model& model) const;

  // Acceleration stage (forward dynamics) outputs.
  Eigen::VectorXd xddot;  ///< (12 nb) ẍ
  /// (joint rows, then any compliant rows) multipliers: the joint force on the bodies is Gᵀμ;
  /// for an integrator, impulses over its last solve.
  Eigen::VectorXd mu;
  std::vector<Mat3> Lambda;  ///< (nb) orthonormality multipliers, if options().compute_lambda

  /// How the joint-row system is solved ("Schur complement Cholesky (supernodal)", "augmented
  /// quasi-definite LDLT (simplicial)", ...), for reports.
  std::string solver_method() const;
  /// The factorization the joint rows' Schur complement actually got: kCholmod, kSimplicial or
  /// kBlockTree (kAuto resolved by the joint graph and size), kCholmod also on the augmented path
  /// and without joint rows.
  SchurFactorization schur_factorization() const;
  /// The redundant joint rows found at this Workspace's first factorization (redundant_rows.h),
  /// or found again where the rank rose since (TangentKktSolver::num_redundancy_detections()).
  const RedundantRows& redundant_rows() const;
  int num_redundancy_detections() const;
  int num_symbolic_analyses() const;
  int num_numeric_factorizations() const;
  /// The augmented path's last solve: ‖K₀z − b‖∞ / (‖K₀‖∞ ‖z‖∞ + ‖b‖∞) after refinement stopped
  /// falling (0 on the Schur path, which does not refine).
  double last_relative_residual() const;
  /// Refinement steps the augmented path's last solve took.
  int last_refinement_steps() const;
  /// The bodies the last factorization took at their constant tangent inertia
  /// (WorkspaceOptions::rotations_from_joint_coordinates; 0 without it).
  int num_constant_tangent_inertias() const;

  /// The solvers' scratch and factor. Internal: its type is defined only inside the library.
  internal::SolverScratch& scratch() { return *scratch_; }
  const internal::SolverScratch& scratch() const { return *scratch_; }

 private:
  const Model* model_;
  WorkspaceOptions options_;
  std::unique_ptr<internal::SolverScratch> scratch_;
};

}  // namespace orthodyn
