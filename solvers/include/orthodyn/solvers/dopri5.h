#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "orthodyn/core/state.h"
#include "orthodyn/export.h"
#include "orthodyn/solvers/integrator.h"
#include "orthodyn/solvers/workspace.h"

namespace orthodyn {

class Model;

/// What Dopri5 does besides its step (IntegratorOptions sets the step policy).
struct Dopri5Options {
  /// Newton corrections of the projection onto Φ(x) = 0 after a step; it stops at round-off
  /// (RattleOptions: every row within 4 floors, or within 64 floors once it stops falling), which
  /// a step's drift of the size of its local error reaches in one or two.
  int max_projection_iterations = 10;
  /// Track the energy error every step (where energy is defined): an output, so computed only
  /// when asked (DESIGN §6).
  bool track_energy = false;
};

/// The explicit Dormand–Prince 5(4) method (Hairer, Nørsett & Wanner, Solving ODEs I, II.5) on
/// the first-order system y = (x, ẋ), y' = (ẋ, ẍ(x, ẋ, t)), ẍ from forward dynamics (the index-1
/// accelerations, G ẍ = γ exactly), projected after every step onto the constraints. For smooth,
/// non-stiff scenes: an explicit step is stable only for h ω ≲ 3 over the fastest mode, so stiff
/// springs, dampers and compliant force elements (which it evaluates as explicit forces, without
/// compliant rows) limit its step where RATTLE and generalized-α are not limited; in return it is
/// fifth order, and with error control it takes long steps where the motion is smooth.
///
/// One step: seven stages (the seventh, at the end point, is the next step's first: FSAL), then,
/// in the metric of M, the positions onto Φ(x) = 0 (orthonormality and joint rows) by Newton
/// corrections Δx = −M⁻¹Gᵀ(GM⁻¹Gᵀ)⁻¹Φ, the minimal-M-norm ones, and the velocities onto G ẋ = 0.
/// The projection moves the state by about the local error, so the kept seventh stage, evaluated
/// before it, differs from f at the projected state by as much: h times that in the next step,
/// below the step's own error. A step from a state other than the one the last step returned (or
/// with another extra force) evaluates its first stage afresh. A run costs six factorizations per
/// step (stages 2 to 7) and one for the velocity projection.
///
/// Error control (IntegratorOptions::rtol > 0) uses the embedded fourth-order solution, with the
/// tolerances of IntegratorOptions, and Advance() does not shorten its steps to land on t_end: it
/// evaluates the continuous extension of the step that passes t_end (fourth order, Hairer's
/// dense output of DOPRI5), projects it, and the next Advance() from the state it returned goes on
/// from its own step. Without error control Step() and Advance() take steps of h of the
/// fifth-order solution.
///
/// @code
///   Dopri5 dopri5(model);
///   IntegratorOptions policy;
///   policy.rtol = policy.atol = 1e-8;
///   dopri5.set_options(policy);
///   dopri5.Advance(&state, 10.0, 1e-3);
/// @endcode
class ORTHODYN_EXPORT Dopri5 final : public Integrator {
 public:
  /// A step whose stages cannot be factored, whose result is not finite or whose projection does
  /// not converge is rejected and retried smaller (stats().rejected_steps and why), as for the
  /// other integrators. WorkspaceOptions::compliant_rows is ignored (always without).
  explicit Dopri5(const Model& model, Dopri5Options options = {},
                  WorkspaceOptions workspace_options = {});

  std::string_view name() const override { return "dopri5"; }
  int order() const override { return 5; }
  const char* label() const override { return "Dormand-Prince 5(4)"; }
  const char* step_caller() const override { return "Dopri5::Step()"; }

  /// Starts a new run: clears the stats, the kept first stage and the dense output.
  void Restart() override;

  const Dopri5Options& method_options() const { return options_; }
  Workspace& workspace() { return ws_; }

 private:
  static constexpr int kStages = 7;
  enum class Outcome { kAccepted, kErrorTooLarge, kFailed };

  void BeginRun(const State& state) override;
  Workspace* ProjectionWorkspace() override { return &ws_; }
  bool TryStep(State* state, double h, const Eigen::VectorXd* extra_force,
               StepFailure* failure) override;
  double ControlledStep(State* state, double h, double h_min,
                        const Eigen::VectorXd* extra_force) override;
  void AdvanceControlled(State* state, double t_end, double h, double h_min,
                         const Eigen::VectorXd* extra_force) override;

  /// One step of h from `state`. With `err` (error control) the step is taken only if its error
  /// estimate, in tolerances, is at most 1 (*err and *worst get it either way). The state is
  /// advanced only when the outcome is kAccepted.
  Outcome Attempt(State* state, double h, const Eigen::VectorXd* extra_force, StepFailure* failure,
                  double* err, Eigen::Index* worst);
  /// Stage i at stage_ (x, ẋ, t set): k_i; false with `failure` when it cannot be factored.
  bool EvaluateStage(int i, const Eigen::VectorXd* extra_force, double t_start,
                     StepFailure* failure);
  /// Projects end_ onto the position and velocity constraints; false with `failure` (and end_
  /// meaningless) when Newton does not converge, a factorization fails or the result is not
  /// finite.
  bool Project(double t_start, StepFailure* failure, double* position_residual,
               double* velocity_residual);
  bool FirstStageValid(const State& state, const Eigen::VectorXd* extra_force) const;
  void KeepFirstStageKey(const State& state, const Eigen::VectorXd* extra_force);
  /// The continuous extension of the last accepted step at t, projected, into *out.
  void Interpolate(double t, State* out);
  static void FillNotFinite(const Model& model, const Eigen::VectorXd& v, double t,
                            const char* what, StepFailure* failure);

  Dopri5Options options_;
  Workspace ws_;
  std::int64_t factorizations_before_run_ = 0;

  // k_i = (ẋ, ẍ) at stage i; k_0 is the first stage, valid for the key below.
  std::array<Eigen::VectorXd, kStages> kx_, kv_;
  State stage_;  // the stage being evaluated; after stage 7 the unprojected end point
  State end_;    // the end point being projected
  bool first_valid_ = false;
  Eigen::VectorXd key_x_, key_xdot_, key_force_;  // where k_0 was evaluated, with which force
  double key_t_ = 0.0;
  bool key_has_force_ = false;
  Eigen::VectorXd err_x_, err_v_;  // y5 − y4

  // Dense output: the last accepted step's coefficients (Hairer's rcont1..5) for x and ẋ, from
  // t_old over h_old; `internal_` is where the steps have reached, `returned_` the interpolated
  // state Advance() last returned (a later Advance() from it goes on from internal_).
  std::array<Eigen::VectorXd, 5> dense_x_, dense_v_;
  double dense_t_ = 0.0, dense_h_ = 0.0;
  bool dense_valid_ = false;
  State internal_, returned_;
  bool returned_valid_ = false;
  double next_h_ = 0.0;  // the step the controller proposed after internal_
};

}  // namespace orthodyn
