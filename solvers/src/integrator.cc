#include "orthodyn/solvers/integrator.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "check_sizes.h"
#include "manifold_projection.h"
#include "orthodyn/core/error.h"
#include "orthodyn/core/invariants.h"
#include "orthodyn/core/model.h"
#include "orthodyn/core/state.h"
#include "orthodyn/solvers/joint_inputs.h"
#include "orthodyn/solvers/workspace.h"
#include "solver_scratch.h"
#include "step_residuals.h"

namespace orthodyn {
namespace {

constexpr double kEpsilon = std::numeric_limits<double>::epsilon();

// The error controller's safety factor and bounds on the change of h per step (Hairer, Nørsett &
// Wanner, Solving ODEs I, II.4): the usual values, which keep rejections rare without creeping.
constexpr double kSafety = 0.9;
constexpr double kMaxGrowth = 4.0;
constexpr double kMaxShrink = 0.2;

}  // namespace

Integrator::Integrator(const Model& model, IntegratorOptions options)
    : model_(&model), options_(options) {}

Integrator::~Integrator() = default;

void Integrator::Restart() {
  stats_ = IntegratorStats{};
  started_ = false;
}

void Integrator::BeginRun(const State&) {}

void Integrator::StartEnergyTracking(const State& state, bool track) {
  if (!track) return;
  const std::optional<double> E = TotalEnergy(*model_, state);
  stats_.energy_defined = E.has_value();
  stats_.initial_energy = E.value_or(0.0);
}

void Integrator::RecordStep(const State& state, double position_residual, double velocity_residual,
                            bool track_energy) {
  ++stats_.steps;
  stats_.max_position_residual = std::max(stats_.max_position_residual, position_residual);
  stats_.max_velocity_residual = std::max(stats_.max_velocity_residual, velocity_residual);
  if (track_energy && stats_.energy_defined) {
    const double E = *TotalEnergy(*model_, state);
    stats_.max_energy_error =
        std::max(stats_.max_energy_error, std::abs(E - stats_.initial_energy));
    stats_.max_energy_gain = std::max(stats_.max_energy_gain, E - stats_.initial_energy);
  }
}

void Integrator::CheckStep(State* state_in, double h, const Eigen::VectorXd* extra_force) {
  const State& state = *state_in;
  internal::CheckStateSizes(*model_, state, step_caller());
  internal::CheckExtraForceSize(*model_, extra_force, step_caller());
  if (!(h > 0.0) || !std::isfinite(h)) {
    throw std::invalid_argument(
        fmt::format("{}: step size must be positive and finite, got {}", step_caller(), h));
  }
  if (!started_) {
    if (options_.project_initial_state) ProjectInitialState(state_in);
    CheckState(*model_, state);
    BeginRun(state);
    started_ = true;
  }
}

void Integrator::ProjectInitialState(State* state) {
  const Model& model = *model_;
  if (!state->x.allFinite() || !state->xdot.allFinite()) return;  // CheckState names the body
  for (int b = 0; b < model.num_bodies(); ++b) {
    // A reflection stays one under the orthonormality rows: CheckState refuses it.
    if (!(state->R(BodyIndex(b)).determinant() > 0.0)) return;
  }
  Workspace* own = ProjectionWorkspace();
  std::optional<Workspace> temporary;
  if (own == nullptr || own->scratch().kkt.structure().compliant_rows) {
    temporary.emplace(model);
    own = &*temporary;
  }
  Workspace& ws = *own;
  internal::SolverScratch& w = ws.scratch();
  w.inputs.Bind(state->x, nullptr, state->t, &state->reference_positions);
  CalcOrthonormalityResiduals(state->x, w.phi_orth);
  CalcJointResiduals(model, w.inputs, w.phi_joint);
  const double position_residual =
      std::max(internal::MaxAbs(w.phi_orth), internal::MaxAbs(w.phi_joint));
  // The velocity residual needs G at x: one factorization, which the projection reuses. A state
  // that cannot be factored is left to the first step, which reports it as a failed step.
  try {
    w.kkt.Factorize(state->x, w.inputs, state->t);
  } catch (const NumericalError&) {
    return;
  }
  w.x_factored = state->x;
  w.kkt.MultiplyJointJacobian(state->xdot, w.phi_joint);
  const double velocity_residual =
      std::max(internal::MaxAbs(w.phi_joint), internal::OrthonormalityVelocityResidual(*state));
  const double x_size = std::max(1.0, internal::MaxAbs(state->x));
  const double v_size = std::max(1.0, internal::MaxAbs(state->xdot));
  if (position_residual <= kInitialProjectionThreshold * x_size &&
      velocity_residual <= kInitialProjectionThreshold * v_size) {
    return;
  }
  State projected = *state;
  StepFailure failure;
  double residual_after = 0.0, velocity_after = 0.0;
  if (!internal::ProjectOntoConstraints(
          model, &projected, &ws, options_.max_initial_projection_iterations, state->t, &failure,
          &residual_after, &velocity_after, &stats_.newton_iterations, "of the initial state")) {
    throw StateError(fmt::format(
        "{}: t = {:.6g}: the initial state is off the constraints (max |Φ| = {:.3g}, max |G ẋ| = "
        "{:.3g}) and could not be projected onto them: {}",
        step_caller(), state->t, position_residual, velocity_residual, failure.what));
  }
  stats_.initial_position_residual = position_residual;
  stats_.initial_velocity_residual = velocity_residual;
  stats_.initial_position_correction = internal::MaxAbs(projected.x - state->x);
  stats_.initial_velocity_correction = internal::MaxAbs(projected.xdot - state->xdot);
  UpdateReferencePositions(model, &projected);
  *state = std::move(projected);
}

double Integrator::ErrorInTolerances(const Eigen::VectorXd& error_x,
                                     const Eigen::VectorXd& error_xdot, const State& start,
                                     const State& end, double h, Eigen::Index* worst) const {
  // Velocities are index-2 unknowns of the constrained equations: near a singular configuration
  // Newton fixes the positions only to about √ε, and that error divided by the step appears in
  // ẋ, so an absolute velocity tolerance would demand ever smaller steps for a floor no step can
  // lower. As in RADAU5's treatment of higher-index variables, a velocity error counts by what it
  // moves the positions over the step: its absolute tolerance is atol / h.
  double err = 0.0;
  *worst = 0;
  auto measure = [&](const Eigen::VectorXd& e, const Eigen::VectorXd& from,
                     const Eigen::VectorXd& to, Eigen::Index offset, double atol) {
    for (Eigen::Index i = 0; i < e.size(); ++i) {
      const double scale = atol + options_.rtol * std::max(std::abs(from(i)), std::abs(to(i)));
      const double ratio = std::abs(e(i)) / scale;
      if (!(ratio <= err)) {  // NaN compares false: a non-finite error is the worst
        err = ratio;
        *worst = offset + i;
      }
    }
  };
  measure(error_x, start.x, end.x, 0, options_.atol);
  measure(error_xdot, start.xdot, end.xdot, start.x.size(), options_.atol / h);
  return err;
}

void Integrator::CountRejection(const StepFailure& failure) {
  ++stats_.rejected_steps;
  switch (failure.kind) {
    case StepFailure::Kind::kNewton:
      ++stats_.rejected_newton;
      break;
    case StepFailure::Kind::kFactorization:
      ++stats_.rejected_factorization;
      break;
    case StepFailure::Kind::kNotFinite:
      ++stats_.rejected_not_finite;
      break;
  }
}

void Integrator::ThrowBelowMinimum(const StepFailure& failure, double h, double h_min) const {
  throw NumericalError(
      fmt::format("t = {:.9g}: {}: {} at h = {:.3g}; a smaller step would be below h_min = {:.3g}; "
                  "the state is the last one reached",
                  failure.t, label(), failure.what, h, h_min),
      failure.t, failure.element, failure.iterations, failure.residual);
}

void Integrator::Step(State* state, double h, const Eigen::VectorXd* extra_force) {
  CheckStep(state, h, extra_force);
  const double h_min = options_.h_min > 0.0
                           ? options_.h_min
                           : std::ldexp(h, -std::max(0, options_.max_step_halvings));
  StepWithHalvings(state, h, extra_force, h_min);
}

void Integrator::StepWithHalvings(State* state, double h, const Eigen::VectorXd* extra_force,
                                  double h_min) {
  StepFailure failure;
  if (TryStep(state, h, extra_force, &failure)) {
    stats_.min_step = stats_.min_step == 0.0 ? h : std::min(stats_.min_step, h);
    stats_.max_step = std::max(stats_.max_step, h);
    return;
  }
  CountRejection(failure);
  // Two halves converge where one step did not (Newton's matrix is the one at the start, and
  // contracts faster the less the step turns the bodies); they are steps of the same method.
  if (0.5 * h < h_min * (1.0 - 1e-12)) ThrowBelowMinimum(failure, h, h_min);
  StepWithHalvings(state, 0.5 * h, extra_force, h_min);
  StepWithHalvings(state, 0.5 * h, extra_force, h_min);
}

void Integrator::Advance(State* state, double t_end, double h, const Eigen::VectorXd* extra_force) {
  CheckStep(state, h, extra_force);
  if (!(t_end >= state->t)) {
    throw std::invalid_argument(fmt::format("{}: Advance() to t = {} from t = {}: t_end is behind",
                                            label(), t_end, state->t));
  }
  if (!(options_.rtol > 0.0)) {
    while (t_end - state->t > TimeRoundoff(state->t)) {
      // t_end a whole number of steps away arrives with t's round-off: a last step within a
      // millionth of h is taken whole rather than leaving a sliver behind.
      const double remaining = t_end - state->t;
      Step(state, remaining <= h * (1.0 + 1e-6) ? remaining : h, extra_force);
    }
    return;
  }
  AdvanceControlled(state, t_end, std::min(h, options_.h_max),
                    options_.h_min > 0.0 ? options_.h_min : 0.0, extra_force);
}

double Integrator::TimeRoundoff(double t) { return 16.0 * kEpsilon * std::max(1.0, std::abs(t)); }

void Integrator::AdvanceControlled(State* state, double t_end, double h, double h_min,
                                   const Eigen::VectorXd* extra_force) {
  if (start_ == nullptr) {
    start_ = std::make_unique<State>(*state);
    big_ = std::make_unique<State>(*state);
    difference_ = std::make_unique<State>(*state);
  }
  while (t_end - state->t > TimeRoundoff(state->t)) {
    const double remaining = t_end - state->t;
    // Land on t_end without a sliver of a last step.
    const double trial = h >= remaining ? remaining : std::min(h, 0.5 * remaining + 0.5 * h);
    h = ControlledStep(state, trial, std::max(h_min, TimeRoundoff(state->t)), extra_force);
  }
}

void Integrator::ThrowErrorBelowMinimum(const State& state, double err, Eigen::Index worst,
                                        double h, double h_min) const {
  const int body = static_cast<int>((worst % state.x.size()) / kBodyCoords);
  StepFailure too_large;
  too_large.t = state.t;
  too_large.element = model_->BodyLabel(BodyIndex(body));
  too_large.residual = err;
  too_large.what = fmt::format(
      "the local error estimate is {:.3g} times the tolerance (rtol {:g}, atol {:g}), worst "
      "at {} ({})",
      err, options_.rtol, options_.atol, too_large.element,
      worst < state.x.size() ? "position" : "velocity");
  ThrowBelowMinimum(too_large, h, h_min);
}

double Integrator::ControlledStep(State* state, double h, double h_min,
                                  const Eigen::VectorXd* extra_force) {
  const int p = order();
  bool rejected_before = false;
  for (;;) {
    *start_ = *state;
    *big_ = *state;
    StepFailure failure;
    const std::int64_t steps_before = stats_.steps;
    const bool ok = TryStep(big_.get(), h, extra_force, &failure) &&
                    TryStep(state, 0.5 * h, extra_force, &failure) &&
                    TryStep(state, 0.5 * h, extra_force, &failure);
    // A step-doubling attempt counts as one step of h/2 pair in stats: the single step is only
    // the estimate.
    if (!ok) {
      *state = *start_;
      stats_.steps = steps_before;
      CountRejection(failure);
      if (0.25 * h < h_min) ThrowBelowMinimum(failure, h, h_min);
      h *= 0.25;
      rejected_before = true;
      continue;
    }
    stats_.steps = steps_before + 2;
    // Richardson: the two half steps' error is (y_h − y_{h/2}) / (2^p − 1) to leading order.
    const double richardson = 1.0 / (std::ldexp(1.0, p) - 1.0);
    difference_->x = richardson * (state->x - big_->x);
    difference_->xdot = richardson * (state->xdot - big_->xdot);
    Eigen::Index worst = 0;
    const double err =
        ErrorInTolerances(difference_->x, difference_->xdot, *start_, *state, h, &worst);
    if (err <= 1.0) {
      stats_.min_step = stats_.min_step == 0.0 ? 0.5 * h : std::min(stats_.min_step, 0.5 * h);
      stats_.max_step = std::max(stats_.max_step, 0.5 * h);
      double factor = err > 0.0 ? kSafety * std::pow(err, -1.0 / (p + 1)) : kMaxGrowth;
      factor = std::clamp(factor, kMaxShrink, rejected_before ? 1.0 : kMaxGrowth);
      return std::min(h * factor, options_.h_max);
    }
    *state = *start_;
    ++stats_.rejected_steps;
    ++stats_.rejected_error;
    const double factor = std::clamp(kSafety * std::pow(err, -1.0 / (p + 1)), kMaxShrink, 1.0);
    if (h * factor < h_min) ThrowErrorBelowMinimum(*state, err, worst, h, h_min);
    h *= factor;
    rejected_before = true;
  }
}

}  // namespace orthodyn
