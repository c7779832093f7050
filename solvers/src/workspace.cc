#include "orthodyn/solvers/workspace.h"

#include <limits>
#include <stdexcept>

#include "orthodyn/core/model.h"
#include "solver_scratch.h"

namespace orthodyn {
namespace internal {

SolverScratch::SolverScratch(const Model& model, std::shared_ptr<const KktStructure> structure,
                             SchurFactorization factorization)
    : inputs(model, structure->num_groups), kkt(model, structure, factorization) {
  const Eigen::Index n = model.num_coordinates();
  const Eigen::Index m = structure->num_rows;
  const Eigen::Index n_orth = kOrthonormalityRows * model.num_bodies();
  f.setZero(n);
  rhs.setZero(n);
  s_orth.setZero(n_orth);
  s_joint.setZero(m);
  phi_orth.setZero(n_orth);
  phi_joint.setZero(m);
  u.setZero(n);
  du.setZero(n);
  x_trial.setZero(n);
  x_factored.setConstant(n, std::numeric_limits<double>::quiet_NaN());
  phi_floor.setZero(m);
}

}  // namespace internal

Workspace::Workspace(const Model& model, WorkspaceOptions options)
    : Workspace(model, MakeKktStructure(model, ReducedSolve::kAutomatic, options.compliant_rows),
                options) {}

Workspace::Workspace(const Model& model, std::shared_ptr<const KktStructure> structure,
                     WorkspaceOptions options)
    : model_(&model),
      options_(options),
      scratch_(std::make_unique<internal::SolverScratch>(model, std::move(structure),
                                                         options.schur_factorization)) {
  if (options_.rotations_from_joint_coordinates)
    scratch_->kkt.UseConstantTangentInertiaAtRotations();
  xddot.setZero(model.num_coordinates());
  mu.setZero(scratch_->kkt.structure().num_rows);
  if (options_.compute_lambda) Lambda.assign(static_cast<size_t>(model.num_bodies()), Mat3::Zero());
}

Workspace::~Workspace() = default;

void Workspace::CheckBelongsTo(const Model& model) const {
  if (&model != model_) throw std::logic_error("Workspace was built for another Model");
}

std::string Workspace::solver_method() const { return scratch_->kkt.method(); }

const RedundantRows& Workspace::redundant_rows() const { return scratch_->kkt.redundant_rows(); }
int Workspace::num_redundancy_detections() const {
  return scratch_->kkt.num_redundancy_detections();
}
SchurFactorization Workspace::schur_factorization() const {
  return scratch_->kkt.schur_factorization();
}
int Workspace::num_symbolic_analyses() const { return scratch_->kkt.num_analyses(); }
int Workspace::num_numeric_factorizations() const { return scratch_->kkt.num_factorizations(); }
double Workspace::last_relative_residual() const { return scratch_->kkt.last_relative_residual(); }
int Workspace::num_constant_tangent_inertias() const {
  return scratch_->kkt.num_constant_tangent_inertias();
}
int Workspace::last_refinement_steps() const { return scratch_->kkt.last_refinement_steps(); }

}  // namespace orthodyn
