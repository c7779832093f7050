#pragma once

#include <string>

#include "orthodyn/export.h"
#include "orthodyn/solvers/forward_dynamics.h"
#include "orthodyn/solvers/integrator.h"
#include "orthodyn/solvers/integrator_stats.h"
#include "orthodyn/solvers/workspace.h"

namespace orthodyn {

class Model;
struct State;

/// Newton on Φ(x_{n+1}) = 0 stops at round-off, measured row by row; nothing here is in metres or
/// kilograms, so the same options serve a watch and a crane.
///
/// The round-off floor of a row is what evaluating it at a correctly rounded x can miss by: a
/// joint row Φ_i is a sum of terms whose sizes add up to about |G_i| |x| (G_i its Jacobian row,
/// |·| entrywise; G is evaluated at x_n, and x_{n+1} differs by h u, which changes the sum only in
/// its last digits), and rounding x and evaluating the sum make an error of a few ε |G_i| |x| —
/// ε |G_i| |x| / |Φ_i| is the condition number of the row's evaluation times ε. A second part
/// comes from the solves: x_{n+1} = x_n + h u, and u comes out of the KKT solve with an error of
/// about cond(K̂) ε ‖u‖ spread over all its entries (K̂ the equilibrated matrix, cond of order 1
/// to 100 for sane mechanisms), so a row whose own terms vanish (a ball joint at a body's origin
/// on the world's origin: Φ = a) still sees an error of the size of the coordinates' round-off,
/// ε max(1, max |x|), lengths in the model's unit. So the floor of a joint row is
/// ε (|G_i| |x| + max(1, max |x|)): in metres for rows in metres, growing with the size of the
/// coordinates and of the joint offsets; and 2ε for the orthonormality rows r_kᵀr_l − δ_kl
/// (entries of R are at most 1, |G_i| |x| = 2 Σ|r_k||r_l| ≤ 2). The Newton correction itself adds
/// about cond(K̂) ε |Φ|, far below the floor once |Φ| is near it, so the floor is what the
/// iteration can reach; a step converges when every row is within `newton_roundoff_factor`
/// floors of 0, which a well-posed step reaches in a few iterations.
///
/// Near the floor the residual wanders instead of falling (evaluation error is not smooth), and
/// the bound on the evaluation error of a sum of n terms is n ε rather than ε: Newton also stops
/// when the worst row, in floors, has not fallen by a factor 4 over the last two iterations (a
/// contraction slower than 1/2 per iteration) while it is within `newton_stagnation_factor` floors
/// (n ≤ 32 terms per row in the built-in joints, times 2 for the rounding of x), divided by
/// 1 − ρ, where ρ is the contraction per iteration measured while the residual was far above the
/// floor: an iteration that removes only 1 − ρ of the error per step settles at noise / (1 − ρ)
/// (a fast-spinning light link, h |ω| ≈ 0.6, gives ρ ≈ 0.5 and needs it). Outside that bound
/// a residual that stops falling is a real failure (a step too large for simplified Newton) and
/// is reported after max_newton_iterations.
///
/// RATTLE conserves energy and momentum to round-off only when Φ = 0 is solved so; the defaults
/// keep max |Φ| within a few ε of the coordinates' size.
struct RattleOptions {
  /// Converged when every row |Φ_i| ≤ newton_roundoff_factor · floor_i.
  double newton_roundoff_factor = 4.0;
  /// Stagnation accepted when every row |Φ_i| ≤ newton_stagnation_factor · floor_i.
  double newton_stagnation_factor = 64.0;
  int max_newton_iterations = 50;
  /// A step whose Newton iteration does not converge is rejected (the state is left as it was)
  /// and taken as two half steps, down to h / 2^max_step_halvings; only then Step throws
  /// (IntegratorOptions::max_step_halvings, which this sets).
  int max_step_halvings = 6;
  /// Track the energy error every step (where energy is defined): an output, so computed only
  /// when asked (DESIGN §6), at one energy evaluation per step.
  bool track_energy = false;
};

/// RATTLE on X (DESIGN §4): second order, symplectic, time-reversible; position and velocity
/// constraints (orthonormality and joints) hold to solver tolerance after every step.
///
/// Force elements on the compliant path (ForcePath::kCompliant: joint and point spring-dampers,
/// URDF damping) are rows g(x) of the same system, solved for with the joint forces. Both half
/// kicks apply the spring force −k (g_n + g_{n+1}) / 2 (the trapezoidal rule: second order, a
/// linear spring's energy conserved, stable at any k). The damper force is
/// −d ((1 − a) ġ_n + a ḡ) in the first kick and −d ((1 − a) (2ḡ − ġ_n) + a ġ_{n+1}) in the
/// second, ḡ = (g_{n+1} − g_n) / h, with the implicit weight a = z / (1 + z), z = h d over the
/// row's effective mass (TangentKktSolver::SetCompliantRows): a damper the step resolves
/// (z ≪ 1, a = O(h)) is explicit to O(h³) and the step stays second order; one it does not
/// (z ≫ 1) becomes implicit, as in Lacoursière's SPOOK, and damps instead of blowing up. The
/// first kick's row, k/2 (g_n + g_{n+1}) + d ((1 − a) ġ_n + a ḡ) + (2/h) λ = 0, linearizes to
/// G u + D λ = s with D = 2 / (h² α), α = k/2 + a d/h; the second kick adds
/// −(h k/2) G (ẋ_{n+1} − u) = O(h²) to its spring force so that its row has the same D and one
/// factorization per step still serves both. Linear analysis (m = 1): every eigenvalue of the
/// step map lies in the closed unit disc for all h²k and h d.
///
/// One step: half kick and drift with the multipliers chosen by simplified Newton so that
/// Φ(x_{n+1}) = 0 (the Newton matrix is the KKT matrix at x_n), then a half kick at x_{n+1}
/// projected onto G(x_{n+1}) ẋ = 0. The factor at x_{n+1} serves that projection and the next
/// step's Newton, so a run costs one numeric factorization per step (plus one at the start).
///
/// @code
///   Rattle rattle(model);
///   for (int n = 0; n < 1000; ++n) rattle.Step(&state, 1e-3);
/// @endcode
class ORTHODYN_EXPORT Rattle final : public Integrator {
 public:
  /// Step() and Advance() are Integrator's: a step whose Newton iteration does not converge in
  /// max_newton_iterations, whose end cannot be factored or whose velocities are not finite is
  /// rejected and retried smaller (stats().rejected_steps and why). Its NumericalError names the
  /// element with the largest residual, or the one whose pivot failed.
  explicit Rattle(const Model& model, RattleOptions options = {},
                  WorkspaceOptions workspace_options = {});

  std::string_view name() const override { return "rattle"; }
  int order() const override { return 2; }
  const char* label() const override { return "RATTLE"; }
  const char* step_caller() const override { return "Rattle::Step()"; }

  /// Starts a new run from whatever state the next Step gets: clears the stats and the initial
  /// energy, the predictor and the numeric factor (the next Step refactors), keeps the symbolic
  /// analysis.
  void Restart() override;

  Workspace& workspace() { return ws_; }

 private:
  void BeginRun(const State& state) override;
  Workspace* ProjectionWorkspace() override { return &ws_; }
  /// One RATTLE step; false, with the state untouched, when it fails.
  bool TryStep(State* state, double h, const Eigen::VectorXd* extra_force,
               StepFailure* failure) override;
  void FactorAt(const State& state, double h);
  /// The compliant rows' g at the state, into g_start_ (ġ, from the factor, is the caller's).
  void ReadCompliantPositions(const State& state);
  /// Leaves the state as the step found it after a failure past the drift.
  void RestoreStart(State* state);
  /// The next step starts its Newton iteration without the predictor.
  void ForgetPredictor();
  std::string ElementOfResidualRow(int row) const;

  RattleOptions options_;
  Workspace ws_;
  std::int64_t factorizations_before_run_ = 0;  // the Workspace's count when the run began
  bool velocity_dependent_forces_ = false;
  ForceSelection force_selection_ = ForceSelection::kAll;  // which elements are forces here
  // Without velocity-dependent elements the force at the end of a step is the force at the start
  // of the next (same x and t); it is kept, with where it was evaluated, so that a step evaluates
  // the elements once.
  Eigen::VectorXd end_force_;
  double end_force_t_ = 0.0;
  bool end_force_valid_ = false;
  // Predictor: c_n, the sum of step n's Newton corrections to the constraint right-hand side
  // (−Φ_k / h per iteration, plus the prediction it started from), compensates the constraints'
  // curvature over the step; it is a smooth function of time, so the next step starts from its
  // extrapolation over the last steps (the workspace's StepExtrapolation: of the order, up to 7,
  // that the differences of c say misses least; up to 3 where rows may lose rank) and Newton
  // only removes what that misses. Measured with Robot/Step at 1 ms, the quadratic
  // extrapolation this replaces left panda at 3.13 Newton iterations per step (now 1.78) and ur5
  // at 1.55 (0.99). Valid for steps that continue from the state the last one ended in, at the
  // same h (predictor_h_); a step from anywhere else forgets the history.
  // Compliant rows: rows num_joint_rows_ .. of the solver's, one per compliant element row.
  int num_joint_rows_ = 0, num_compliant_rows_ = 0, n_c_groups_ = 0;
  Eigen::VectorXd compliant_k_, compliant_d_;  // per row
  double compliance_h_ = 0.0;  // the h that the factor's compliant rows were formed for
  // At the factored configuration: the damper weight a and D (TangentKktSolver).
  Eigen::VectorXd compliant_a_, compliant_D_;
  // This step's first-kick row in the units of g: g_{n+1} + c₁ g_n + e + h D λ = 0.
  Eigen::VectorXd compliant_c1_, compliant_e_, first_kick_a_;
  Eigen::VectorXd g_start_, gdot_start_;  // g(x_n), G(x_n) ẋ_n
  // Some compliant row has a spring (k > 0). Without one, g_n cancels from every row: it enters
  // as (1 + c₁) g_n with c₁ = −1 and as g_{n+1} − g_n, so g_start_ stays 0 and is never read
  // from the bodies (URDF damping: a joint-coordinate damper, whose g is an angle, atan2 each).
  bool compliant_springs_ = false;
  Eigen::VectorXd g_end_, lambda_c_;  // the estimate of g(x_{n+1}), the first kick's λ
  Eigen::VectorXd bias_c_;            // (V̇ẋ)_n = −γ of the compliant rows at the start
  Eigen::VectorXd floor_base_c_;      // ε (|G||x| + scale) of the compliant rows
  // The step's start, to restore it when a step fails after the drift.
  Eigen::VectorXd start_x_, start_xdot_, start_reference_;
  double start_t_ = 0.0;
  Eigen::VectorXd total_orth_, total_joint_;  // this step's c, accumulating
  double predictor_h_ = 0.0;
};

}  // namespace orthodyn
