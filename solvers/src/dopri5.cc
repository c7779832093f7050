#include "orthodyn/solvers/dopri5.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "manifold_projection.h"
#include "orthodyn/core/error.h"
#include "orthodyn/core/model.h"
#include "orthodyn/solvers/forward_dynamics.h"
#include "orthodyn/solvers/joint_inputs.h"
#include "solver_scratch.h"
#include "step_residuals.h"

namespace orthodyn {
namespace {

// The controller (Hairer, Nørsett & Wanner I, II.4), with the constants of Integrator's
// step-doubling one, so that both methods react alike: safety 0.9, the step grows at most ×4 and
// shrinks at most ×5 per step, and not at all right after a rejection.
constexpr double kSafety = 0.9;
constexpr double kMaxGrowth = 4.0;
constexpr double kMaxShrink = 0.2;

// Dormand & Prince (1980), the tableau of DOPRI5 (Hairer, Nørsett & Wanner I, Table II.5.2).
constexpr double kC[7] = {0.0, 1.0 / 5, 3.0 / 10, 4.0 / 5, 8.0 / 9, 1.0, 1.0};
constexpr double kA[7][6] = {
    {},
    {1.0 / 5},
    {3.0 / 40, 9.0 / 40},
    {44.0 / 45, -56.0 / 15, 32.0 / 9},
    {19372.0 / 6561, -25360.0 / 2187, 64448.0 / 6561, -212.0 / 729},
    {9017.0 / 3168, -355.0 / 33, 46732.0 / 5247, 49.0 / 176, -5103.0 / 18656},
    // The fifth-order weights b: stage 7 is the end point (FSAL).
    {35.0 / 384, 0.0, 500.0 / 1113, 125.0 / 192, -2187.0 / 6784, 11.0 / 84},
};
// b − b̂: y5 − y4 = h Σ e_i k_i.
constexpr double kE[7] = {71.0 / 57600,      0.0,        -71.0 / 16695, 71.0 / 1920,
                          -17253.0 / 339200, 22.0 / 525, -1.0 / 40};
// The continuous extension's fifth coefficient (Hairer's DOPRI5, dense output of order 4).
constexpr double kD[7] = {-12715105075.0 / 11282082432.0,  0.0,
                          87487479700.0 / 32700410799.0,   -10690763975.0 / 1880347072.0,
                          701980252875.0 / 199316789632.0, -1453857185.0 / 822651844.0,
                          69997945.0 / 29380423.0};

using internal::MaxAbs;
using internal::OrthonormalityVelocityResidual;

WorkspaceOptions WithoutCompliantRows(WorkspaceOptions options) {
  // Forward dynamics evaluates the compliant elements as forces; an explicit method has no use
  // for their rows.
  options.compliant_rows = false;
  return options;
}

}  // namespace

Dopri5::Dopri5(const Model& model, Dopri5Options options, WorkspaceOptions workspace_options)
    : Integrator(model, IntegratorOptions{}),
      options_(options),
      ws_(model, WithoutCompliantRows(workspace_options)),
      stage_(model),
      end_(model),
      internal_(model),
      returned_(model) {
  stats_.symbolic_analyses = ws_.num_symbolic_analyses();
  const Eigen::Index n = model.num_coordinates();
  for (int i = 0; i < kStages; ++i) {
    kx_[static_cast<size_t>(i)].setZero(n);
    kv_[static_cast<size_t>(i)].setZero(n);
  }
  for (size_t i = 0; i < dense_x_.size(); ++i) {
    dense_x_[i].setZero(n);
    dense_v_[i].setZero(n);
  }
  for (Eigen::VectorXd* v : {&key_x_, &key_xdot_, &key_force_, &err_x_, &err_v_}) v->setZero(n);
}

void Dopri5::Restart() {
  Integrator::Restart();
  stats_.symbolic_analyses = ws_.num_symbolic_analyses();
  factorizations_before_run_ = ws_.num_numeric_factorizations();
  first_valid_ = false;
  dense_valid_ = false;
  returned_valid_ = false;
}

void Dopri5::BeginRun(const State& state) { StartEnergyTracking(state, options_.track_energy); }

bool Dopri5::FirstStageValid(const State& state, const Eigen::VectorXd* extra_force) const {
  if (!first_valid_ || state.t != key_t_ || state.x != key_x_ || state.xdot != key_xdot_) {
    return false;
  }
  if ((extra_force != nullptr) != key_has_force_) return false;
  return extra_force == nullptr || *extra_force == key_force_;
}

void Dopri5::KeepFirstStageKey(const State& state, const Eigen::VectorXd* extra_force) {
  key_x_ = state.x;
  key_xdot_ = state.xdot;
  key_t_ = state.t;
  key_has_force_ = extra_force != nullptr;
  if (key_has_force_) key_force_ = *extra_force;
  first_valid_ = true;
}

void Dopri5::FillNotFinite(const Model& model, const Eigen::VectorXd& v, double t, const char* what,
                           StepFailure* failure) {
  internal::FillNotFinite(model, v, t, what, failure);
}

bool Dopri5::EvaluateStage(int i, const Eigen::VectorXd* extra_force, double t_start,
                           StepFailure* failure) {
  const Model& model = this->model();
  if (!stage_.x.allFinite() || !stage_.xdot.allFinite()) {
    const Eigen::VectorXd& bad = stage_.x.allFinite() ? stage_.xdot : stage_.x;
    FillNotFinite(
        model, bad, t_start,
        i == 0 ? "the state at the start of the step is" : "the state at a stage of the step is",
        failure);
    return false;
  }
  try {
    CalcForwardDynamics(model, stage_, &ws_, extra_force);
  } catch (const NumericalError& e) {
    ws_.scratch().x_factored.setConstant(std::numeric_limits<double>::quiet_NaN());
    failure->kind = StepFailure::Kind::kFactorization;
    failure->t = t_start;
    failure->element = e.element();
    failure->what = fmt::format("the factorization at stage {} failed: {}", i + 1, e.what());
    return false;
  }
  if (!ws_.xddot.allFinite()) {
    FillNotFinite(model, ws_.xddot, t_start, "the accelerations at a stage of the step are",
                  failure);
    return false;
  }
  kx_[static_cast<size_t>(i)] = stage_.xdot;
  kv_[static_cast<size_t>(i)] = ws_.xddot;
  return true;
}

bool Dopri5::Project(double t_start, StepFailure* failure, double* position_residual,
                     double* velocity_residual) {
  return internal::ProjectOntoConstraints(model(), &end_, &ws_, options_.max_projection_iterations,
                                          t_start, failure, position_residual, velocity_residual,
                                          &stats_.newton_iterations);
}

Dopri5::Outcome Dopri5::Attempt(State* state, double h, const Eigen::VectorXd* extra_force,
                                StepFailure* failure, double* err, Eigen::Index* worst) {
  const Model& model = this->model();
  const double t = state->t;
  stage_.reference_positions = state->reference_positions;
  if (!FirstStageValid(*state, extra_force)) {
    first_valid_ = false;
    stage_.x = state->x;
    stage_.xdot = state->xdot;
    stage_.t = t;
    if (!EvaluateStage(0, extra_force, t, failure)) return Outcome::kFailed;
    KeepFirstStageKey(*state, extra_force);
  }
  for (int i = 1; i < kStages; ++i) {
    stage_.x = state->x;
    stage_.xdot = state->xdot;
    for (int j = 0; j < i; ++j) {
      const double a = h * kA[i][j];
      if (a == 0.0) continue;
      stage_.x.noalias() += a * kx_[static_cast<size_t>(j)];
      stage_.xdot.noalias() += a * kv_[static_cast<size_t>(j)];
    }
    stage_.t = i == kStages - 1 ? t + h : t + kC[i] * h;
    if (!EvaluateStage(i, extra_force, t, failure)) return Outcome::kFailed;
  }
  // stage_ is now the fifth-order end point, kx_[6], kv_[6] its derivative.

  if (err != nullptr) {
    err_x_.setZero();
    err_v_.setZero();
    for (int i = 0; i < kStages; ++i) {
      if (kE[i] == 0.0) continue;
      err_x_.noalias() += (h * kE[i]) * kx_[static_cast<size_t>(i)];
      err_v_.noalias() += (h * kE[i]) * kv_[static_cast<size_t>(i)];
    }
    *err = ErrorInTolerances(err_x_, err_v_, *state, stage_, h, worst);
    if (std::isnan(*err)) {
      FillNotFinite(model, err_x_.allFinite() ? err_v_ : err_x_, t,
                    "the error estimate of the step is", failure);
      return Outcome::kFailed;
    }
    if (*err > 1.0) return Outcome::kErrorTooLarge;
  }

  end_.x = stage_.x;
  end_.xdot = stage_.xdot;
  end_.t = t + h;
  end_.reference_positions = state->reference_positions;
  double position_residual = 0.0, velocity_residual = 0.0;
  if (!Project(t, failure, &position_residual, &velocity_residual)) return Outcome::kFailed;

  if (err != nullptr) {
    // Hairer's rcont1..5 from the start, the unprojected end and the stages.
    auto coefficients = [&](std::array<Eigen::VectorXd, 5>& d, const Eigen::VectorXd& y0,
                            const Eigen::VectorXd& y1, const std::array<Eigen::VectorXd, 7>& k) {
      d[0] = y0;
      d[1] = y1 - y0;
      d[2] = h * k[0] - d[1];
      d[3] = d[1] - h * k[6] - d[2];
      d[4].setZero();
      for (size_t i = 0; i < 7; ++i) {
        if (kD[i] != 0.0) d[4].noalias() += (h * kD[i]) * k[i];
      }
    };
    coefficients(dense_x_, state->x, stage_.x, kx_);
    coefficients(dense_v_, state->xdot, stage_.xdot, kv_);
    dense_t_ = t;
    dense_h_ = h;
    dense_valid_ = true;
  }

  // FSAL: the last stage is the next step's first.
  kx_[0].swap(kx_[6]);
  kv_[0].swap(kv_[6]);
  state->x = end_.x;
  state->xdot = end_.xdot;
  state->t = t + h;
  // No angle moves by π in a step the error control or the caller found small enough.
  if (model.num_joint_positions() > 0) UpdateReferencePositions(model, state);
  KeepFirstStageKey(*state, extra_force);
  stats_.numeric_factorizations = ws_.num_numeric_factorizations() - factorizations_before_run_;
  RecordStep(*state, position_residual, velocity_residual, options_.track_energy);
  return Outcome::kAccepted;
}

bool Dopri5::TryStep(State* state, double h, const Eigen::VectorXd* extra_force,
                     StepFailure* failure) {
  // A fixed step leaves the dense output behind: a later Advance() starts from its state.
  returned_valid_ = false;
  return Attempt(state, h, extra_force, failure, nullptr, nullptr) == Outcome::kAccepted;
}

double Dopri5::ControlledStep(State* state, double h, double h_min,
                              const Eigen::VectorXd* extra_force) {
  // The estimate is of the fourth-order solution's error: exponent 1 / (4 + 1).
  constexpr double kExponent = -1.0 / 5.0;
  bool rejected_before = false;
  for (;;) {
    StepFailure failure;
    double err = 0.0;
    Eigen::Index worst = 0;
    const Outcome outcome = Attempt(state, h, extra_force, &failure, &err, &worst);
    if (outcome == Outcome::kFailed) {
      CountRejection(failure);
      if (0.25 * h < h_min) ThrowBelowMinimum(failure, h, h_min);
      h *= 0.25;
      rejected_before = true;
      continue;
    }
    if (outcome == Outcome::kAccepted) {
      stats_.min_step = stats_.min_step == 0.0 ? h : std::min(stats_.min_step, h);
      stats_.max_step = std::max(stats_.max_step, h);
      double factor = err > 0.0 ? kSafety * std::pow(err, kExponent) : kMaxGrowth;
      factor = std::clamp(factor, kMaxShrink, rejected_before ? 1.0 : kMaxGrowth);
      return std::min(h * factor, options().h_max);
    }
    ++stats_.rejected_steps;
    ++stats_.rejected_error;
    const double factor = std::clamp(kSafety * std::pow(err, kExponent), kMaxShrink, 1.0);
    if (h * factor < h_min) ThrowErrorBelowMinimum(*state, err, worst, h, h_min);
    h *= factor;
    rejected_before = true;
  }
}

void Dopri5::Interpolate(double t, State* out) {
  const double theta = (t - dense_t_) / dense_h_;
  const double theta1 = 1.0 - theta;
  auto evaluate = [&](const std::array<Eigen::VectorXd, 5>& d, Eigen::VectorXd* y) {
    *y = d[0] + theta * (d[1] + theta1 * (d[2] + theta * (d[3] + theta1 * d[4])));
  };
  evaluate(dense_x_, &end_.x);
  evaluate(dense_v_, &end_.xdot);
  end_.t = t;
  end_.reference_positions = internal_.reference_positions;
  StepFailure failure;
  double position_residual = 0.0, velocity_residual = 0.0;
  if (!Project(dense_t_, &failure, &position_residual, &velocity_residual)) {
    throw NumericalError(fmt::format("t = {:.9g}: {}: the dense output at t = {:.9g}: {}",
                                     failure.t, label(), t, failure.what),
                         failure.t, failure.element, failure.iterations, failure.residual);
  }
  stats_.max_position_residual = std::max(stats_.max_position_residual, position_residual);
  stats_.max_velocity_residual = std::max(stats_.max_velocity_residual, velocity_residual);
  out->x = end_.x;
  out->xdot = end_.xdot;
  out->t = t;
  out->reference_positions = internal_.reference_positions;
  if (model().num_joint_positions() > 0) UpdateReferencePositions(model(), out);
}

void Dopri5::AdvanceControlled(State* state, double t_end, double h, double h_min,
                               const Eigen::VectorXd* extra_force) {
  // The caller hands back what the last Advance() returned, with the same force: the steps go on
  // from where they had reached (the step past that point stays valid), instead of from the
  // interpolated state.
  const bool resume = returned_valid_ && dense_valid_ && state->t == returned_.t &&
                      state->x == returned_.x && state->xdot == returned_.xdot &&
                      FirstStageValid(internal_, extra_force);
  returned_valid_ = false;
  if (resume) {
    h = next_h_;
  } else {
    internal_ = *state;
    dense_valid_ = false;
  }
  try {
    while (t_end - internal_.t > TimeRoundoff(internal_.t)) {
      h = ControlledStep(&internal_, h, std::max(h_min, TimeRoundoff(internal_.t)), extra_force);
    }
  } catch (const NumericalError&) {
    *state = internal_;  // the last state reached
    throw;
  }
  next_h_ = h;
  if (dense_valid_ && std::abs(internal_.t - t_end) > TimeRoundoff(t_end)) {
    Interpolate(t_end, state);
  } else {
    *state = internal_;
  }
  // Also when a step landed on t_end: the next Advance() from here goes on with the step the
  // controller proposed, not with the caller's first trial step.
  returned_ = *state;
  returned_valid_ = dense_valid_;
}

}  // namespace orthodyn
