#include "orthodyn/solvers/rattle.h"

#include <fmt/format.h>

#include <cmath>

#include "orthodyn/core/error.h"
#include "orthodyn/core/invariants.h"
#include "orthodyn/core/model.h"
#include "orthodyn/core/state.h"
#include "orthodyn/solvers/forward_dynamics.h"

namespace orthodyn {
namespace {

// How far above the tolerance a stagnating Newton residual may sit and still count as round-off.
constexpr double kRoundOffFloor = 16.0;

double MaxAbs(const Eigen::VectorXd& v) { return v.size() == 0 ? 0.0 : v.cwiseAbs().maxCoeff(); }

double OrthonormalityVelocityResidual(const State& state) {
  double worst = 0.0;
  for (int b = 0; b < state.num_bodies(); ++b) {
    const Mat3 W = state.R(BodyIndex(b)).transpose() * state.Xdot(BodyIndex(b)).leftCols<3>();
    worst = std::max(worst, (W + W.transpose()).cwiseAbs().maxCoeff());
  }
  return worst;
}

}  // namespace

Rattle::Rattle(const Model& model, RattleOptions options, WorkspaceOptions workspace_options)
    : model_(&model), options_(options), ws_(model, workspace_options) {
  stats_.symbolic_analyses = ws_.kkt.num_analyses();
  for (const auto& element : model.force_elements()) {
    velocity_dependent_forces_ = velocity_dependent_forces_ || element->depends_on_velocity();
  }
}

void Rattle::Restart() {
  stats_ = IntegratorStats{};
  stats_.symbolic_analyses = ws_.kkt.num_analyses();
  factorizations_before_run_ = ws_.kkt.num_factorizations();
  started_ = false;
}

void Rattle::FactorAt(const State& state) {
  ws_.inputs.Bind(state.x, nullptr, state.t, &state.reference_positions);
  ws_.kkt.Factorize(state.x, ws_.inputs, state.t);
  ws_.x_factored = state.x;
}

std::string Rattle::ElementWithLargestResidual() const {
  const Model& model = *model_;
  Eigen::Index row_orth = 0, row_joint = 0;
  const double orth = ws_.phi_orth.size() ? ws_.phi_orth.cwiseAbs().maxCoeff(&row_orth) : 0.0;
  const double joint = ws_.phi_joint.size() ? ws_.phi_joint.cwiseAbs().maxCoeff(&row_joint) : 0.0;
  if (joint > orth) {
    const int j = ws_.kkt.structure().row_joint[static_cast<size_t>(row_joint)];
    return fmt::format("joint '{}'", model.joint(JointIndex(j)).name());
  }
  const int b = static_cast<int>(row_orth / kOrthonormalityRows);
  return fmt::format("body '{}' (orthonormality of R)", model.body(BodyIndex(b)).name());
}

void Rattle::Step(State* state, double h, const Eigen::VectorXd* extra_force) {
  const Model& model = *model_;
  Workspace& ws = ws_;
  if (!started_) {
    CheckState(model, *state);
    if (options_.track_energy) {
      const std::optional<double> E = TotalEnergy(model, *state);
      stats_.energy_defined = E.has_value();
      stats_.initial_energy = E.value_or(0.0);
    }
    started_ = true;
  }
  if (extra_force != nullptr && extra_force->size() != model.num_coordinates()) {
    throw std::invalid_argument(
        fmt::format("Rattle::Step(): extra force has {} entries, expected {}", extra_force->size(),
                    model.num_coordinates()));
  }
  if (!(h > 0.0) || !std::isfinite(h)) {
    throw std::invalid_argument(
        fmt::format("Rattle::Step(): step size must be positive, got {}", h));
  }
  // The factor is reused from the previous step unless the caller moved the state.
  if (state->x != ws.x_factored) FactorAt(*state);

  const double t = state->t;
  // First half kick and drift. Start from u = ẋ + h/2 ẍ, the solution of the KKT system at x_n
  // with right-hand side (M ẋ + h/2 f, h/2 γ); Newton corrections (0, −Φ/h) keep its first block.
  ws.inputs.Bind(state->x, &state->xdot, t, &state->reference_positions);
  CalcGeneralizedForces(model, *state, ws.f);
  if (extra_force != nullptr) ws.f += *extra_force;
  MultiplyMassMatrix(model, state->xdot, ws.rhs);
  ws.rhs.noalias() += (0.5 * h) * ws.f;
  CalcGamma(model, *state, &ws);
  ws.s_orth *= 0.5 * h;
  ws.s_joint *= 0.5 * h;
  ws.kkt.Solve(ws.rhs, ws.s_orth, ws.s_joint, &ws.u, &ws.mu);

  ws.rhs.setZero();
  int iterations = 0;
  double residual = 0.0;  // max |Φ|
  double scaled = 0.0;    // the same with joint rows relative to the size of the coordinates
  for (;;) {
    ws.x_trial = state->x;
    ws.x_trial.noalias() += h * ws.u;
    ws.inputs.Bind(ws.x_trial, nullptr, t + h, &state->reference_positions);
    CalcOrthonormalityResiduals(ws.x_trial, ws.phi_orth);
    CalcJointResiduals(model, ws.inputs, ws.phi_joint);
    // Orthonormality rows are dimensionless; joint rows are lengths whose round-off grows with the
    // size of the coordinates, so their tolerance scales with max |x|.
    const double previous = scaled;
    const double length_scale = std::max(1.0, MaxAbs(ws.x_trial));
    const double orth = MaxAbs(ws.phi_orth), joint = MaxAbs(ws.phi_joint);
    residual = std::max(orth, joint);
    scaled = std::max(orth, joint / length_scale);
    const double tolerance = options_.newton_tolerance;
    if (scaled <= tolerance) break;
    // Near round-off the residual stops shrinking; that is convergence, not failure.
    if (iterations > 0 && scaled > 0.5 * previous && scaled <= kRoundOffFloor * tolerance) break;
    if (iterations == options_.max_newton_iterations || !std::isfinite(scaled)) {
      const std::string element = ElementWithLargestResidual();
      throw NumericalError(
          fmt::format(
              "t = {:.6g}: RATTLE: Newton on the position constraints did not converge in "
              "{} iterations (max |Φ| = {:.3g} at {}, tolerance {:.3g}); try a smaller step",
              t, iterations, residual, element, tolerance),
          t, element, iterations, residual);
    }
    ws.s_orth = (-1.0 / h) * ws.phi_orth;
    ws.s_joint = (-1.0 / h) * ws.phi_joint;
    ws.kkt.Solve(ws.rhs, ws.s_orth, ws.s_joint, &ws.du, &ws.mu);
    ws.u += ws.du;
    ++iterations;
  }
  stats_.newton_iterations += iterations;

  // Second half kick at x_{n+1}, projected onto the velocity constraints. Velocity-dependent
  // forces (dampers) are evaluated at 2 u − ẋ_n = ẋ_{n+1} + O(h²), which keeps the step second
  // order without making the kick implicit.
  state->x.swap(ws.x_trial);
  state->t = t + h;
  // No angle moves by π in one step that Newton converged on, so the new reference is unambiguous.
  if (model.num_joint_positions() > 0) UpdateReferencePositions(model, state);
  if (velocity_dependent_forces_) {
    ws.du = state->xdot;  // ẋ_n
    state->xdot = 2.0 * ws.u - ws.du;
  } else {
    state->xdot = ws.u;
  }
  FactorAt(*state);
  ws.inputs.Bind(state->x, &state->xdot, state->t, &state->reference_positions);
  CalcGeneralizedForces(model, *state, ws.f);
  if (extra_force != nullptr) ws.f += *extra_force;
  MultiplyMassMatrix(model, ws.u, ws.rhs);
  ws.rhs.noalias() += (0.5 * h) * ws.f;
  ws.s_orth.setZero();
  ws.s_joint.setZero();
  ws.kkt.Solve(ws.rhs, ws.s_orth, ws.s_joint, &state->xdot, &ws.mu);

  ++stats_.steps;
  stats_.numeric_factorizations = ws.kkt.num_factorizations() - factorizations_before_run_;
  stats_.max_position_residual = std::max(stats_.max_position_residual, residual);
  ws.kkt.MultiplyJointJacobian(state->xdot, ws.phi_joint);
  const double velocity_residual =
      std::max(MaxAbs(ws.phi_joint), OrthonormalityVelocityResidual(*state));
  stats_.max_velocity_residual = std::max(stats_.max_velocity_residual, velocity_residual);
  if (options_.track_energy && stats_.energy_defined) {
    const double E = *TotalEnergy(model, *state);
    stats_.max_energy_error =
        std::max(stats_.max_energy_error, std::abs(E - stats_.initial_energy));
  }
}

}  // namespace orthodyn
