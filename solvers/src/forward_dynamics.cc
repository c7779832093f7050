#include "orthodyn/solvers/forward_dynamics.h"

#include "check_sizes.h"
#include "orthodyn/core/model.h"
#include "orthodyn/core/state.h"
#include "orthodyn/solvers/workspace.h"
#include "solver_scratch.h"

namespace orthodyn {

void CalcGeneralizedForces(const Model& model, const State& state, Eigen::Ref<Eigen::VectorXd> f,
                           ForceSelection selection) {
  f.setZero();
  const auto& elements = model.force_elements();
  for (size_t i = 0; i < elements.size(); ++i) {
    if (selection == ForceSelection::kExplicitOnly && model.is_compliant_element(i)) continue;
    elements[i]->AddGeneralizedForce(model, state, f);
  }
}

void MultiplyMassMatrix(const Model& model, const Eigen::VectorXd& v,
                        Eigen::Ref<Eigen::VectorXd> r) {
  for (int b = 0; b < model.num_bodies(); ++b) {
    Eigen::Map<Mat34>(r.data() + kBodyCoords * b).noalias() =
        Eigen::Map<const Mat34>(v.data() + kBodyCoords * b) * model.body(BodyIndex(b)).N();
  }
}

namespace internal {

void CalcGamma(const Model& model, const State& state, SolverScratch* scratch) {
  for (int b = 0; b < model.num_bodies(); ++b) {
    const auto Rdot = state.Xdot(BodyIndex(b)).leftCols<3>();
    const Mat3 C = -2.0 * Rdot.transpose() * Rdot;
    scratch->s_orth.segment<kOrthonormalityRows>(kOrthonormalityRows * b) << C(0, 0), C(0, 1),
        C(0, 2), C(1, 1), C(1, 2), C(2, 2);
  }
  for (int j = 0; j < scratch->inputs.num_groups(); ++j) {
    const Joint& joint = model.row_group(j);
    joint.CalcGamma(scratch->inputs.input(j),
                    scratch->s_joint.segment(model.row_group_offset(j), joint.num_rows()));
  }
}

}  // namespace internal

void CalcForwardDynamics(const Model& model, const State& state, Workspace* ws,
                         const Eigen::VectorXd* extra_force, ForceSelection selection) {
  ws->CheckBelongsTo(model);
  internal::CheckStateSizes(model, state, "CalcForwardDynamics()");
  internal::CheckExtraForceSize(model, extra_force, "CalcForwardDynamics()");
  internal::SolverScratch& s = ws->scratch();
  s.inputs.Bind(state.x, &state.xdot, state.t, &state.reference_positions);
  CalcGeneralizedForces(model, state, s.f, selection);
  if (extra_force != nullptr) s.f += *extra_force;
  s.kkt.Factorize(state.x, s.inputs, state.t);
  s.x_factored = state.x;
  internal::CalcGamma(model, state, &s);
  s.kkt.Solve(s.f, s.s_orth, s.s_joint, &ws->xddot, &ws->mu);
  if (ws->options().compute_lambda) s.kkt.RecoverLambda(ws->xddot, s.f, ws->mu, &ws->Lambda);
}

}  // namespace orthodyn
