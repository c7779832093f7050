#include "orthodyn/solvers/workspace.h"

#include <stdexcept>

#include "orthodyn/core/model.h"

namespace orthodyn {

Workspace::Workspace(const Model& model, WorkspaceOptions options)
    : Workspace(model, MakeKktStructure(model), options) {}

Workspace::Workspace(const Model& model, std::shared_ptr<const KktStructure> structure,
                     WorkspaceOptions options)
    : inputs(model), kkt(model, std::move(structure)), model_(&model), options_(options) {
  const Eigen::Index n = model.num_coordinates();
  const Eigen::Index m = model.num_joint_rows();
  const Eigen::Index n_orth = kOrthonormalityRows * model.num_bodies();
  xddot.setZero(n);
  mu.setZero(m);
  if (options_.compute_lambda) Lambda.assign(static_cast<size_t>(model.num_bodies()), Mat3::Zero());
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
}

void Workspace::CheckBelongsTo(const Model& model) const {
  if (&model != model_) throw std::logic_error("Workspace was built for another Model");
}

}  // namespace orthodyn
