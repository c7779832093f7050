#pragma once

#include <Eigen/Core>
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "orthodyn/export.h"
#include "orthodyn/solvers/integrator_stats.h"

namespace orthodyn {

class Model;
struct State;
class Workspace;

/// Step-size policy shared by every integrator (DESIGN §4, "step rejection").
struct IntegratorOptions {
  /// Error control in Advance(): with rtol > 0 the step follows an estimate of the local error in
  /// x and ẋ (step doubling, or the method's embedded estimate where it has one: dopri5), so that
  /// |e_i| ≤ atol + rtol |x_i| for every position and |e_i| ≤ atol / h + rtol |ẋ_i| for every
  /// velocity (an index-2 unknown: its error counts by what it moves the positions over the step
  /// h); with rtol = 0 Advance() takes steps of the h it is given.
  double rtol = 0.0;
  double atol = 1e-8;
  /// A step that must be rejected below h_min ends the run with NumericalError. 0: the step given
  /// to Step() or Advance() halved max_step_halvings times.
  double h_min = 0.0;
  /// The largest step error control may take (Advance's h when infinite).
  double h_max = std::numeric_limits<double>::infinity();
  /// Step(): a rejected step is retried as two halves, at most this many times over (when h_min
  /// does not stop it earlier).
  int max_step_halvings = 6;
  /// The first step of a run projects a state off the constraint manifold (a joint apart, a
  /// rotation not quite orthonormal, a velocity that breaks a joint) onto the position and then
  /// the velocity constraints, each correction the least in the mass metric; the sizes of the
  /// corrections are in IntegratorStats. A state on the manifold to kInitialProjectionThreshold is
  /// left as it is. Off: such a state is refused (StateError) or corrected by the first step.
  bool project_initial_state = true;
  /// Newton corrections the initial projection may take (it starts from 1 mm, not from a step's
  /// round-off).
  int max_initial_projection_iterations = 30;
};

/// A state whose largest constraint residual (|Φ| of the joint and orthonormality rows, |G ẋ| of
/// their velocities) is above this, relative to max(1, |x|) and max(1, |ẋ|), is projected at the
/// start of a run; below it the first step's own Newton corrects it.
inline constexpr double kInitialProjectionThreshold = 1e-10;

/// Why one attempt at a step was rejected; the state is then the one the attempt started from.
struct StepFailure {
  enum class Kind { kNewton, kFactorization, kNotFinite };
  Kind kind = Kind::kNewton;
  double t = 0.0;         ///< the start of the attempted step
  int iterations = 0;     ///< Newton iterations spent
  double residual = 0.0;  ///< the residual that failed (max |Φ|), when there is one
  std::string element;    ///< the joint, body or force element at fault
  std::string what;       ///< one clause: what failed, with the numbers
};

/// One interface for every integrator (RATTLE, generalized-α): fixed steps with rejection, or an
/// interval with error control, and the same statistics (DESIGN §4).
///
/// @code
///   std::unique_ptr<Integrator> integrator = MakeIntegrator("rattle", model);
///   integrator->Advance(&state, 10.0, 1e-3);
/// @endcode
class ORTHODYN_EXPORT Integrator {
 public:
  virtual ~Integrator();
  Integrator(const Integrator&) = delete;
  Integrator& operator=(const Integrator&) = delete;

  /// "rattle", "generalized-alpha", "dopri5", as MakeIntegrator takes it.
  virtual std::string_view name() const = 0;
  /// The method's order, for the error estimate.
  virtual int order() const = 0;
  /// How messages name the method ("RATTLE") and its Step ("Rattle::Step()").
  virtual const char* label() const = 0;
  virtual const char* step_caller() const = 0;

  /// Advances `state` by h. `extra_force` (12 per body, generalized, e.g. joint efforts) is held
  /// over the step. An attempt that fails (Newton diverges, a factorization fails, the result is
  /// not finite) is rejected, the state left as it was, and the step retried as two halves.
  /// @throws StateError if the state does not fit the model or, on the first step of a run,
  ///   cannot be simulated; std::invalid_argument for h ≤ 0 or an extra force of the wrong size.
  /// @throws NumericalError with the time, the element at fault and the residual when the step
  ///   would have to go below h_min (or below h / 2^max_step_halvings); the state is then the
  ///   last one reached, never a non-finite one.
  void Step(State* state, double h, const Eigen::VectorXd* extra_force = nullptr);

  /// Advances `state` to t_end. Without error control (rtol = 0), steps of h (the last one
  /// shortened to land on t_end), each as Step(). With it, h is the first trial step and the
  /// step then follows the error estimate between h_min and h_max, rejected steps counted in
  /// stats() (dopri5 steps past t_end and interpolates there). Throws as Step() does.
  void Advance(State* state, double t_end, double h, const Eigen::VectorXd* extra_force = nullptr);

  /// Starts a new run from whatever state the next step gets: clears the statistics and any
  /// history the method keeps (predictors, factors at an old state).
  virtual void Restart();

  const IntegratorStats& stats() const { return stats_; }
  const IntegratorOptions& options() const { return options_; }
  void set_options(const IntegratorOptions& options) { options_ = options; }
  const Model& model() const { return *model_; }

 protected:
  Integrator(const Model& model, IntegratorOptions options);

  /// One attempt at a step of h from `state`: true with the state advanced, or false with the
  /// state as it was and `failure` filled. Counts steps and Newton iterations in stats_.
  virtual bool TryStep(State* state, double h, const Eigen::VectorXd* extra_force,
                       StepFailure* failure) = 0;
  /// Called before the first step of a run (after the state's sizes were checked).
  virtual void BeginRun(const State& state);
  /// The integrator's own Workspace, for the initial projection to factor in (so that the first
  /// step finds its factor there), or nullptr for a temporary one, whose set-up costs as much as
  /// the integrator's at every run's start. A Workspace with compliant rows is not used: the
  /// projection holds the joint rows alone.
  virtual Workspace* ProjectionWorkspace() { return nullptr; }
  /// The energy at the start of a run, when `track` (an output, computed only when asked).
  void StartEnergyTracking(const State& state, bool track);
  /// A step ended at `state`: counts it, and records its residuals and, when tracked, the
  /// energy error.
  void RecordStep(const State& state, double position_residual, double velocity_residual,
                  bool track_energy);

  /// Advance() with error control, once the arguments are checked: from `state` to t_end, h the
  /// first trial step (at most h_max), no step below h_min (0: none but round-off of t). The
  /// default steps by ControlledStep(), the last one shortened to land on t_end; a method with
  /// dense output may instead step past t_end and interpolate.
  virtual void AdvanceControlled(State* state, double t_end, double h, double h_min,
                                 const Eigen::VectorXd* extra_force);
  /// One error-controlled step from `state`; returns the step to try next. The default estimates
  /// the error by step doubling; a method with an embedded estimate overrides it.
  virtual double ControlledStep(State* state, double h, double h_min,
                                const Eigen::VectorXd* extra_force);
  /// The local error (e_x, e_ẋ) of a step from `start` to `end` in units of the tolerances: the
  /// largest |e_i| / (atol_i + rtol max(|start_i|, |end_i|)), its entry of (x, ẋ) in `worst`.
  /// A velocity's atol is atol / h (see the definition).
  double ErrorInTolerances(const Eigen::VectorXd& error_x, const Eigen::VectorXd& error_xdot,
                           const State& start, const State& end, double h,
                           Eigen::Index* worst) const;
  /// Counts a rejected attempt in stats_, by its kind.
  void CountRejection(const StepFailure& failure);
  [[noreturn]] void ThrowBelowMinimum(const StepFailure& failure, double h, double h_min) const;
  /// The NumericalError of a step whose local error estimate, `err` times the tolerance (worst at
  /// entry `worst` of (x, ẋ)), would need a step below h_min.
  [[noreturn]] void ThrowErrorBelowMinimum(const State& state, double err, Eigen::Index worst,
                                           double h, double h_min) const;
  /// A step shorter than this does not move t (round-off of t).
  static double TimeRoundoff(double t);

  IntegratorStats stats_;

 private:
  void CheckStep(State* state, double h, const Eigen::VectorXd* extra_force);
  void ProjectInitialState(State* state);
  void StepWithHalvings(State* state, double h, const Eigen::VectorXd* extra_force, double h_min);

  const Model* model_;
  IntegratorOptions options_;
  bool started_ = false;
  // Step doubling: the step's start, the single step, and the difference of the two ends.
  std::unique_ptr<State> start_, big_, difference_;
};

/// The integrators available by name: "rattle", "generalized-alpha", "dopri5".
ORTHODYN_EXPORT std::vector<std::string> IntegratorNames();

/// An integrator of `model` by name (IntegratorNames()), with default method options.
/// @throws std::invalid_argument naming the unknown integrator and the known ones.
ORTHODYN_EXPORT std::unique_ptr<Integrator> MakeIntegrator(std::string_view name,
                                                           const Model& model,
                                                           IntegratorOptions options = {});

}  // namespace orthodyn
