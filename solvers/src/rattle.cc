#include "orthodyn/solvers/rattle.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "check_sizes.h"
#include "orthodyn/core/error.h"
#include "orthodyn/core/invariants.h"
#include "orthodyn/core/model.h"
#include "orthodyn/core/state.h"
#include "orthodyn/solvers/forward_dynamics.h"
#include "solver_scratch.h"
#include "step_residuals.h"

namespace orthodyn {
namespace {

constexpr double kEpsilon = std::numeric_limits<double>::epsilon();
// Round-off floor of an orthonormality row r_kᵀr_l − δ_kl: ε |G_i| |x| with |G_i| |x| ≤ 2.
constexpr double kOrthonormalityFloor = 2.0 * kEpsilon;

using internal::MaxAbs;
using internal::OrthonormalityVelocityResidual;

}  // namespace

namespace {
WorkspaceOptions WithCompliantRows(const Model& model, WorkspaceOptions options) {
  options.compliant_rows = model.num_compliant_groups() > 0;
  return options;
}

IntegratorOptions StepPolicy(const RattleOptions& options) {
  IntegratorOptions policy;
  policy.max_step_halvings = options.max_step_halvings;
  return policy;
}
}  // namespace

Rattle::Rattle(const Model& model, RattleOptions options, WorkspaceOptions workspace_options)
    : Integrator(model, StepPolicy(options)),
      options_(options),
      ws_(model, WithCompliantRows(model, workspace_options)) {
  stats_.symbolic_analyses = ws_.num_symbolic_analyses();
  ws_.scratch().kkt.KeepAbsJacobianTimesAbsX();  // the round-off floors, at every factorization
  const KktStructure& structure = ws_.scratch().kkt.structure();
  const auto& elements = model.force_elements();
  for (size_t i = 0; i < elements.size(); ++i) {
    const bool solved_for = structure.compliant_rows && model.is_compliant_element(i);
    velocity_dependent_forces_ =
        velocity_dependent_forces_ || (!solved_for && elements[i]->depends_on_velocity());
  }
  if (!velocity_dependent_forces_) end_force_.setZero(model.num_coordinates());
  // Without compliant rows in the structure (the augmented path) those elements stay forces.
  force_selection_ =
      structure.compliant_rows ? ForceSelection::kExplicitOnly : ForceSelection::kAll;
  num_joint_rows_ = structure.num_joint_rows;
  num_compliant_rows_ = structure.num_rows - structure.num_joint_rows;
  n_c_groups_ = structure.num_groups - model.num_joints();
  for (Eigen::VectorXd* v :
       {&compliant_k_, &compliant_d_, &compliant_a_, &compliant_D_, &compliant_c1_, &compliant_e_,
        &first_kick_a_, &g_start_, &gdot_start_, &g_end_, &lambda_c_, &floor_base_c_, &bias_c_}) {
    v->setZero(num_compliant_rows_);
  }
  for (int i = 0; i < (structure.compliant_rows ? model.num_compliant_groups() : 0); ++i) {
    const CompliantRows& rows = model.compliant_group(i);
    const int off = model.row_group_offset(model.num_joints() + i) - num_joint_rows_;
    compliant_k_.segment(off, rows.num_rows()).setConstant(rows.stiffness());
    compliant_d_.segment(off, rows.num_rows()).setConstant(rows.damping());
    compliant_springs_ = compliant_springs_ || rows.stiffness() != 0.0;
  }
  start_x_.setZero(model.num_coordinates());
  start_xdot_.setZero(model.num_coordinates());
  start_reference_.setZero(model.num_joint_positions());
  const Eigen::Index n_orth = kOrthonormalityRows * model.num_bodies();
  const Eigen::Index n_joint = structure.num_rows;
  total_orth_.setZero(n_orth);
  total_joint_.setZero(n_joint);
  // Where the rows may lose rank at an instant (loops), a high order is not worth its risk: near
  // a four-bar's collinear passage the corrections c_n turn with the rows' near-null space, and
  // with 6 or more points RATTLE at fixed 1 ms steps reached configurations next to the passage
  // from which Newton diverged at every step size (error_control_test.cc, the fixed-step run).
  // With at most 4 points (up to the quadratic extrapolation RATTLE had before) it passes all
  // 20 passages; trees, whose rows keep their rank, take the full order.
  constexpr int kPredictorPointsWhereRowsMayLoseRank = 4;
  const int predictor_points = ws_.scratch().kkt.may_lose_rank()
                                   ? kPredictorPointsWhereRowsMayLoseRank
                                   : internal::StepExtrapolation::kMaxPoints;
  ws_.scratch().orth_corrections.Resize(n_orth, predictor_points);
  ws_.scratch().joint_corrections.Resize(n_joint, predictor_points);
}

void Rattle::Restart() {
  Integrator::Restart();
  stats_.symbolic_analyses = ws_.num_symbolic_analyses();
  factorizations_before_run_ = ws_.num_numeric_factorizations();
  end_force_valid_ = false;
  ForgetPredictor();
  // A new run refactors at its first state even when that equals where the last run ended: the
  // factor was taken at the last run's time and reference angles, which a plugin joint's Jacobian
  // may depend on, and a run must not depend on what ran before it (RunBatch).
  ws_.scratch().x_factored.setConstant(std::numeric_limits<double>::quiet_NaN());
}

void Rattle::FactorAt(const State& state, double h) {
  internal::SolverScratch& s = ws_.scratch();
  if (num_compliant_rows_ > 0 && h != compliance_h_) {
    s.kkt.SetCompliantRows(h, compliant_k_, compliant_d_);
    compliance_h_ = h;
  }
  s.inputs.Bind(state.x, nullptr, state.t, &state.reference_positions);
  s.kkt.Factorize(state.x, s.inputs, state.t);
  s.x_factored = state.x;
  if (num_compliant_rows_ > 0) {
    compliant_a_ = s.kkt.compliant_weight();
    compliant_D_ = s.kkt.compliance();
  }
}

void Rattle::ReadCompliantPositions(const State& state) {
  if (!compliant_springs_) return;  // g_start_ = 0 serves (rattle.h)
  internal::SolverScratch& s = ws_.scratch();
  const int first = model().num_joints();
  s.inputs.Bind(state.x, nullptr, state.t, &state.reference_positions);
  CalcRowGroupResiduals(model(), s.inputs, first, first + n_c_groups_, s.phi_joint);
  g_start_ = s.phi_joint.tail(num_compliant_rows_);
}

void Rattle::RestoreStart(State* state) {
  state->x = start_x_;
  state->xdot = start_xdot_;
  state->t = start_t_;
  if (state->reference_positions.size() == start_reference_.size()) {
    state->reference_positions = start_reference_;
  }
  ForgetPredictor();
  end_force_valid_ = false;
  // The factor belongs to the failed end point; the next attempt refactors at the start.
  ws_.scratch().x_factored.setConstant(std::numeric_limits<double>::quiet_NaN());
}

// Rows 0 .. 6 nb − 1 are orthonormality rows, then the joint rows.
std::string Rattle::ElementOfResidualRow(int row) const {
  const Model& model = this->model();
  const internal::SolverScratch& s = ws_.scratch();
  const int n_orth = static_cast<int>(s.phi_orth.size());
  if (row >= n_orth) {
    return model.RowGroupLabel(s.kkt.structure().row_joint[static_cast<size_t>(row - n_orth)]);
  }
  const int b = row / kOrthonormalityRows;
  return fmt::format("body '{}' (orthonormality of R)", model.body(BodyIndex(b)).name());
}

void Rattle::ForgetPredictor() {
  ws_.scratch().orth_corrections.Reset();
  ws_.scratch().joint_corrections.Reset();
}

void Rattle::BeginRun(const State& state) { StartEnergyTracking(state, options_.track_energy); }

bool Rattle::TryStep(State* state, double h, const Eigen::VectorXd* extra_force,
                     StepFailure* failure) {
  const Model& model = this->model();
  internal::SolverScratch& ws = ws_.scratch();
  const Eigen::Index n_c = num_compliant_rows_;
  const Eigen::Index n_j = num_joint_rows_;
  // The factor is reused from the previous step unless the caller moved the state (or, with
  // compliant rows, the step changed: their diagonal depends on h).
  const bool moved = state->x != ws.x_factored;
  // A start that cannot be factored is the caller's state: no smaller step helps, so it throws.
  if (moved || (n_c > 0 && h != compliance_h_)) FactorAt(*state, h);
  if (n_c > 0 && moved) {
    ws.kkt.MultiplyCompliantJacobian(state->xdot, gdot_start_);  // the factor is at state->x
    ReadCompliantPositions(*state);
  }

  const double t = state->t;
  // Round-off floors of the joint rows (RattleOptions): ε (|G_i| |x| + max(1, max |x|)) with G
  // and x at x_n; the floor is a scale, and x_{n+1} changes it only in its last digits.
  // |G| |x| comes with the factor, which is at state->x.
  const double coordinate_scale = std::max(1.0, MaxAbs(state->x));
  ws.phi_floor = kEpsilon * (ws.kkt.abs_jacobian_x().array() + coordinate_scale).matrix();
  if (n_c > 0) floor_base_c_ = ws.phi_floor.tail(n_c);

  // First half kick and drift. Start from u = ẋ + h/2 ẍ, the solution of the KKT system at x_n
  // with right-hand side (M ẋ + h/2 f, h/2 γ); Newton corrections (0, −Φ/h) keep its first block.
  ws.inputs.Bind(state->x, &state->xdot, t, &state->reference_positions);
  // Unmoved since the last step ended (or since a rejected attempt from here): the kept force
  // was evaluated at this very configuration and time.
  const bool reuse_force = end_force_valid_ && !moved && end_force_t_ == t;
  if (reuse_force) {
    ws.f = end_force_;
  } else {
    CalcGeneralizedForces(model, *state, ws.f, force_selection_);
  }
  if (extra_force != nullptr) ws.f += *extra_force;
  MultiplyMassMatrix(model, state->xdot, ws.rhs);
  ws.rhs.noalias() += (0.5 * h) * ws.f;
  internal::CalcGamma(model, *state, &ws);
  // g̈ = G ẍ − γ: the compliant rows' curvature term, for their second-order estimate of g_{n+1}.
  if (n_c > 0) bias_c_ = -ws.s_joint.tail(n_c);
  ws.s_orth *= 0.5 * h;
  ws.s_joint *= 0.5 * h;
  // Compliant rows (rattle.h): α g_{n+1} + (k/2 − a d/h) g_n + d (1 − a) ġ_n + (2/h) λ = 0,
  // divided by α, with g_{n+1} = g_n + h G u + h²/2 (V̇ẋ)_n: G u + D λ = −((1 + c₁) g_n + e +
  // h²/2 (V̇ẋ)_n) / h. That estimate of g_{n+1} is exact to O(h³) and linear in u, so these rows
  // hold exactly after the first solve and every Newton correction keeps them (their residual
  // is not re-evaluated: g read from the bodies would see the hard rows' corrections off the
  // manifold, where G, the velocity map, is not g's gradient); g is read from the bodies once per
  // step, at x_{n+1}, for the next step.
  for (Eigen::Index i = 0; i < n_c; ++i) {
    const double k = compliant_k_(i), d = compliant_d_(i), a = compliant_a_(i);
    const double alpha = 0.5 * k + a * d / h;
    // α = 0: no stiffness and a damper whose row moves nothing (a vanishing Jacobian): no force.
    compliant_c1_(i) = alpha > 0.0 ? (0.5 * k - a * d / h) / alpha : 0.0;
    compliant_e_(i) = alpha > 0.0 ? d * (1.0 - a) * gdot_start_(i) / alpha : 0.0;
    first_kick_a_(i) = a;
    ws.s_joint(n_j + i) =
        -((1.0 + compliant_c1_(i)) * g_start_(i) + compliant_e_(i) + 0.5 * h * h * bias_c_(i)) / h;
  }
  if (moved || predictor_h_ != h) ForgetPredictor();
  ws.orth_corrections.Predict(&total_orth_);
  ws.joint_corrections.Predict(&total_joint_);
  ws.s_orth += total_orth_;
  ws.s_joint += total_joint_;
  ws.kkt.Solve(ws.rhs, ws.s_orth, ws.s_joint, &ws.u, &ws_.mu);
  if (n_c > 0) lambda_c_ = ws_.mu.tail(n_c);

  ws.rhs.setZero();
  int iterations = 0;
  double residual = 0.0;  // max |Φ| over the constraint rows
  // The worst row in units of its floor, now and one and two iterations ago.
  double in_floors = 0.0, one_ago = 0.0, two_ago = 0.0;
  // Simplified Newton contracts the error by ρ per iteration (ρ grows with h |ω|, since the matrix
  // is the one at x_n); with evaluation noise e per iteration the error then settles at
  // e / (1 − ρ), not at e. ρ is measured where the residual is far above the floors.
  // Where ρ is large (kinova's fast wrist phases, ρ measured up to 0.58, 8 to 21 iterations):
  // Anderson acceleration over the last m corrections (floor-weighted least squares) took the
  // worst step from 21 iterations to 9 but kinova only from 2.24 to 2.05–2.07 per step (m = 2 to
  // 6), panda not at all, for m vectors per row; solving each body's orthonormality rows exactly
  // at the current tangent part (a local 6 × 6 Newton) gave 2.19, so the slow modes are in the
  // tangent part. Neither is kept.
  double contraction = 0.0;
  int worst_row = 0;
  for (;;) {
    ws.x_trial = state->x;
    ws.x_trial.noalias() += h * ws.u;
    ws.inputs.Bind(ws.x_trial, nullptr, t + h, &state->reference_positions);
    CalcOrthonormalityResiduals(ws.x_trial, ws.phi_orth);
    CalcRowGroupResiduals(model, ws.inputs, 0, model.num_joints(), ws.phi_joint);
    // A compliant row's residual, in the units of g: g_{n+1} + c₁ g_n + e + h D λ with the
    // estimate g_{n+1} above; its floor adds the round-off of the last terms.
    if (n_c > 0) ws.kkt.MultiplyCompliantJacobian(ws.u, g_end_);
    for (Eigen::Index i = 0; i < n_c; ++i) {
      g_end_(i) = g_start_(i) + h * g_end_(i) + 0.5 * h * h * bias_c_(i);
      const double carried = compliant_c1_(i) * g_start_(i) + compliant_e_(i);
      const double force = h * compliant_D_(i) * lambda_c_(i);
      ws.phi_joint(n_j + i) = g_end_(i) + carried + force;
      ws.phi_floor(n_j + i) =
          floor_base_c_(i) + kEpsilon * (std::abs(g_start_(i)) + std::abs(carried) +
                                         std::abs(force) + std::abs(h * h * bias_c_(i)));
    }
    residual = std::max(MaxAbs(ws.phi_orth), MaxAbs(ws.phi_joint.head(n_j)));
    two_ago = one_ago;
    one_ago = in_floors;
    in_floors = internal::ResidualInFloors(ws.phi_orth, kOrthonormalityFloor, ws.phi_joint,
                                           ws.phi_floor, &worst_row);
    if (in_floors <= options_.newton_roundoff_factor) break;
    if (iterations >= 1 && one_ago > 1e3 * options_.newton_stagnation_factor) {
      contraction = std::max(contraction, std::min(in_floors / one_ago, 0.99));
    }
    // Near the floor the residual stops falling; within the bound that is round-off, not failure.
    if (iterations >= 2 && in_floors > 0.25 * two_ago &&
        in_floors <= options_.newton_stagnation_factor / (1.0 - contraction)) {
      break;
    }
    // At a measured contraction ρ the floor is ln(target / residual) / ln ρ iterations away; a
    // step that cannot get there within the limit is rejected now rather than after it.
    const bool hopeless =
        iterations >= 3 && contraction > 0.0 &&
        iterations + std::log(options_.newton_roundoff_factor / in_floors) / std::log(contraction) >
            options_.max_newton_iterations;
    if (iterations == options_.max_newton_iterations || hopeless || !std::isfinite(in_floors)) {
      failure->kind = StepFailure::Kind::kNewton;
      failure->t = t;
      failure->iterations = iterations;
      failure->residual = residual;
      failure->element = ElementOfResidualRow(worst_row);
      const double floor = worst_row < ws.phi_orth.size()
                               ? kOrthonormalityFloor
                               : ws.phi_floor(worst_row - ws.phi_orth.size());
      failure->what = fmt::format(
          "Newton on the position constraints did not converge in {} iterations (max |Φ| = "
          "{:.3g}; worst row at {}: {:.3g} times its round-off floor {:.3g}, tolerance {:g} "
          "floors)",
          iterations, residual, failure->element, in_floors, floor,
          options_.newton_roundoff_factor);
      ForgetPredictor();  // the corrections summed so far belong to a step that is not taken
      stats_.newton_iterations += iterations;
      return false;
    }
    ws.s_orth = (-1.0 / h) * ws.phi_orth;
    ws.s_joint = (-1.0 / h) * ws.phi_joint;
    total_orth_ += ws.s_orth;
    total_joint_ += ws.s_joint;
    ws.kkt.Solve(ws.rhs, ws.s_orth, ws.s_joint, &ws.du, &ws_.mu);
    ws.u += ws.du;
    if (n_c > 0) lambda_c_ += ws_.mu.tail(n_c);
    ++iterations;
  }
  stats_.newton_iterations += iterations;
  // The correction a further iteration would have made: with it the predictor's history holds
  // the c that meets Φ = 0 to the contraction times the last residual, not the c that left that
  // residual, whose noise its extrapolation multiplies. Measured on Robot/Step: Newton
  // iterations per step 1.035 → 0.99 on ur5, 0.90 → 0.80 on the double pendulum.
  total_orth_.noalias() -= (1.0 / h) * ws.phi_orth;
  total_joint_.noalias() -= (1.0 / h) * ws.phi_joint;

  // Second half kick at x_{n+1}, projected onto the velocity constraints. Velocity-dependent
  // explicit forces are evaluated at 2 u − ẋ_n = ẋ_{n+1} + O(h²), which keeps the step second
  // order without making the kick implicit.
  start_x_ = state->x;
  start_xdot_ = state->xdot;
  start_t_ = t;
  if (start_reference_.size() == state->reference_positions.size()) {
    start_reference_ = state->reference_positions;
  }
  state->x.swap(ws.x_trial);
  state->t = t + h;
  // No angle moves by π in one step that Newton converged on, so the new reference is unambiguous.
  if (model.num_joint_positions() > 0) UpdateReferencePositions(model, state);
  if (velocity_dependent_forces_) {
    state->xdot = 2.0 * ws.u - start_xdot_;
  } else {
    state->xdot = ws.u;
  }
  try {
    FactorAt(*state, h);
  } catch (const NumericalError& e) {
    RestoreStart(state);
    failure->kind = StepFailure::Kind::kFactorization;
    failure->t = t;
    failure->element = e.element();
    failure->what = fmt::format("the factorization at the end of the step failed: {}", e.what());
    return false;
  }
  ws.inputs.Bind(state->x, &state->xdot, state->t, &state->reference_positions);
  CalcGeneralizedForces(model, *state, ws.f, force_selection_);
  if (!velocity_dependent_forces_) {
    end_force_ = ws.f;
    end_force_t_ = state->t;
    end_force_valid_ = true;
  }
  if (extra_force != nullptr) ws.f += *extra_force;
  MultiplyMassMatrix(model, ws.u, ws.rhs);
  ws.rhs.noalias() += (0.5 * h) * ws.f;
  ws.s_orth.setZero();
  ws.s_joint.setZero();
  if (n_c > 0) {
    // The second kick's row (rattle.h), with a and D now those at x_{n+1}:
    // G ẋ_{n+1} + D λ₂ = (μ₁ + d (1 − a₀) ġ_n + d a₀ ḡ − d (1 − a) (2ḡ − ġ_n) + (h k/2) G u) / β,
    // β = a d + h k/2, μ₁ = (2/h) λ₁ and a₀ the first kick's weight.
    ws.kkt.MultiplyCompliantJacobian(ws.u, ws.phi_joint.tail(n_c));
    for (Eigen::Index i = 0; i < n_c; ++i) {
      const double k = compliant_k_(i), d = compliant_d_(i), a = compliant_a_(i);
      const double beta = a * d + 0.5 * h * k;
      const double gbar = (g_end_(i) - g_start_(i)) / h;
      const double first_kick_damper = first_kick_a_(i);
      const double numerator =
          (2.0 / h) * lambda_c_(i) +
          d * ((1.0 - first_kick_damper) * gdot_start_(i) + first_kick_damper * gbar) -
          d * (1.0 - a) * (2.0 * gbar - gdot_start_(i)) + 0.5 * h * k * ws.phi_joint(n_j + i);
      ws.s_joint(n_j + i) = beta > 0.0 ? numerator / beta : 0.0;
    }
  }
  ws.kkt.Solve(ws.rhs, ws.s_orth, ws.s_joint, &state->xdot, &ws_.mu);
  if (!state->xdot.allFinite()) {
    Eigen::Index first = 0;
    while (first < state->xdot.size() && std::isfinite(state->xdot(first))) ++first;
    failure->kind = StepFailure::Kind::kNotFinite;
    failure->t = t;
    failure->element = model.BodyLabel(BodyIndex(static_cast<int>(first / kBodyCoords)));
    failure->what = fmt::format(
        "the velocities at the end of the step are not finite (first at {})", failure->element);
    RestoreStart(state);
    return false;
  }

  ws.orth_corrections.Push(total_orth_);
  ws.joint_corrections.Push(total_joint_);
  predictor_h_ = h;
  stats_.numeric_factorizations = ws.kkt.num_factorizations() - factorizations_before_run_;
  ws.kkt.MultiplyJointJacobian(state->xdot, ws.phi_joint);
  const double velocity_residual =
      std::max(MaxAbs(ws.phi_joint.head(n_j)), OrthonormalityVelocityResidual(*state));
  // The next step starts from g read from the bodies at x_{n+1}, and from ġ = G ẋ there, the
  // compliant rows' part of the product just formed (the factor is at x_{n+1}).
  if (n_c > 0) {
    gdot_start_ = ws.phi_joint.tail(n_c);
    ReadCompliantPositions(*state);
  }
  RecordStep(*state, residual, velocity_residual, options_.track_energy);
  return true;
}

}  // namespace orthodyn
