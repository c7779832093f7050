#include "orthodyn/solvers/forward_dynamics.h"

#include "orthodyn/core/model.h"
#include "orthodyn/core/state.h"
#include "orthodyn/solvers/workspace.h"

namespace orthodyn {

void CalcGeneralizedForces(const Model& model, const State& state, Eigen::Ref<Eigen::VectorXd> f) {
  f.setZero();
  for (const auto& element : model.force_elements()) {
    element->AddGeneralizedForce(model, state, f);
  }
}

void MultiplyMassMatrix(const Model& model, const Eigen::VectorXd& v,
                        Eigen::Ref<Eigen::VectorXd> r) {
  for (int b = 0; b < model.num_bodies(); ++b) {
    Eigen::Map<Mat34>(r.data() + kBodyCoords * b).noalias() =
        Eigen::Map<const Mat34>(v.data() + kBodyCoords * b) * model.body(BodyIndex(b)).N();
  }
}

void CalcGamma(const Model& model, const State& state, Workspace* ws) {
  for (int b = 0; b < model.num_bodies(); ++b) {
    const auto Rdot = state.Xdot(BodyIndex(b)).leftCols<3>();
    const Mat3 C = -2.0 * Rdot.transpose() * Rdot;
    ws->s_orth.segment<kOrthonormalityRows>(kOrthonormalityRows * b) << C(0, 0), C(0, 1), C(0, 2),
        C(1, 1), C(1, 2), C(2, 2);
  }
  for (int j = 0; j < model.num_joints(); ++j) {
    const Joint& joint = model.joint(JointIndex(j));
    joint.CalcGamma(ws->inputs.input(j),
                    ws->s_joint.segment(model.joint_row_offset(JointIndex(j)), joint.num_rows()));
  }
}

void CalcForwardDynamics(const Model& model, const State& state, Workspace* ws,
                         const Eigen::VectorXd* extra_force) {
  ws->CheckBelongsTo(model);
  ws->inputs.Bind(state.x, &state.xdot, state.t, &state.reference_positions);
  CalcGeneralizedForces(model, state, ws->f);
  if (extra_force != nullptr) ws->f += *extra_force;
  ws->kkt.Factorize(state.x, ws->inputs, state.t);
  ws->x_factored = state.x;
  CalcGamma(model, state, ws);
  ws->kkt.Solve(ws->f, ws->s_orth, ws->s_joint, &ws->xddot, &ws->mu);
  if (ws->options().compute_lambda) ws->kkt.RecoverLambda(ws->xddot, ws->f, ws->mu, &ws->Lambda);
}

}  // namespace orthodyn
