#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "orthodyn/core/state.h"
#include "orthodyn/export.h"
#include "orthodyn/solvers/integrator.h"
#include "orthodyn/solvers/workspace.h"

namespace orthodyn {

class Model;
namespace internal {
class ConstraintHessian;
class Gmres;
}  // namespace internal

/// NewtonHessian::kWhenSlow brings the Hessians in when one iteration without them reduces the
/// change of x by less than this.
inline constexpr double kSlowNewtonContraction = 0.05;

/// When Newton's matrix includes the constraint forces' derivative in x (GeneralizedAlpha).
enum class NewtonHessian {
  /// From the iteration of a step at which the iteration without it is measured to contract by
  /// less than kSlowNewtonContraction (a fast spin, a large step, a stiff compliant row): where
  /// the simpler iteration is fast, the Hessians cost more than the iterations they save.
  kWhenSlow,
  kAlways,
  kNever,
};

/// Newton on the step's equations stops at round-off, row by row as in RattleOptions: a joint
/// row's floor is ε (|G_i| |x| + c) and an orthonormality row's ε (2 + β' max |ẍ|), where
/// c = max(1, max |x|) + β' max |ẍ| is the round-off of the coordinates themselves (x_{n+1} is
/// the sum of a predicted part and β' ẍ_{n+1}; in a stiff step both are large and cancel, so the
/// rounding of the sum is ε times both); the change of x in the last iteration, β' |Δẍ|, has the
/// floor ε c. A step converges when every row and the change are within `newton_tolerance`
/// floors.
struct GeneralizedAlphaOptions {
  /// The spectral radius of the step at infinite h ω, in [0, 1]: 1 keeps every mode (no
  /// numerical damping), smaller values damp the modes the step does not resolve; a mode it
  /// does resolve (h ω ≪ 1) loses only O((h ω)⁴) of its amplitude per step (at ρ∞ = 0.9,
  /// 7e-13 at h ω = 0.01; at ρ∞ = 0, 5e-9).
  double rho_infinity = 0.9;
  /// Converged when every constraint row and the last change of x are within this many round-off
  /// floors (above).
  double newton_tolerance = 4.0;
  int max_newton_iterations = 20;
  /// When Newton's matrix includes the constraint forces' derivative in x, the joints' Hessian
  /// contractions Σ μₖ ∇²Φₖ and the orthonormality term (below): Newton then converges
  /// quadratically however large the reactions. Without it the iteration contracts linearly, at
  /// about β' |∇²Φ λ| / m, and saves the Hessians' evaluation where that rate is small anyway.
  NewtonHessian newton_hessian = NewtonHessian::kWhenSlow;
  /// Called after every Newton iterate is evaluated, with its number (1, 2, ...), max |Φ| over the
  /// constraint rows and the change of x that led to it (β' max |ẍ^k − ẍ^{k−1}|): for convergence
  /// studies. Unset by default.
  std::function<void(int iteration, double residual, double change)> newton_observer;
  /// After the step, project ẋ_{n+1} onto G(x_{n+1}) ẋ = 0 in the metric of M (the index-3 step
  /// satisfies the velocity constraints only to O(h²)).
  bool project_velocities = true;
  /// Track the energy error every step (where energy is defined): an output, so computed only
  /// when asked (DESIGN §6).
  bool track_energy = false;
};

/// The generalized-α method for the index-3 equations (Chung & Hulbert 1993; Arnold & Brüls,
/// Multibody Syst Dyn 18, 2007; DESIGN §4): implicit, second order, with numerical damping of the
/// unresolved modes set by ρ∞ (α_m = (2ρ∞ − 1)/(ρ∞ + 1), α_f = ρ∞/(ρ∞ + 1),
/// γ = ½ + α_f − α_m, β = ¼ (γ + ½)²). For stiff springs and dampers and large steps, where RATTLE
/// (symplectic, no damping) keeps the unresolved modes ringing.
///
/// One step solves for ẍ_{n+1}, with the Newmark formulas
///   x_{n+1} = x_n + h ẋ_n + h² (½ − β) a_n + h² β a_{n+1},
///   ẋ_{n+1} = ẋ_n + h (1 − γ) a_n + h γ a_{n+1},
///   (1 − α_m) a_{n+1} + α_m a_n = (1 − α_f) ẍ_{n+1} + α_f ẍ_n,
/// the dynamics M ẍ_{n+1} = f(x_{n+1}, ẋ_{n+1}, t_{n+1}) + Gᵀλ and the position constraints
/// Φ(x_{n+1}) = 0 (orthonormality and joints); so dx_{n+1}/dẍ_{n+1} = β' = h² β (1 − α_f) /
/// (1 − α_m) and dẋ_{n+1}/dẍ_{n+1} = γ' = h γ (1 − α_f) / (1 − α_m). The first step of a run
/// starts from a_0 = ẍ_0, with ẍ_0 from forward dynamics in which the compliant elements' forces
/// are those the step itself would apply (below): for an element the step resolves that is the
/// exact ẍ_0 to O(h d/m + h² k/m), for one it does not it keeps the step from overshooting (from
/// the exact ẍ_0, a chain of 1 g bodies stretched at rest with h d/m = 1e4 gains energy ×600).
///
/// Each Newton iteration factors the KKT matrix at the iterate x^k and solves
///   (M − β' H) u − G(x^k)ᵀ λ = f(x^k, ẋ^k) + extra − β' H ẍ^k,
///   G(x^k) u = G(x^k) ẍ^k − Φ(x^k) / β'
/// for the next iterate u = ẍ^{k+1}, where H = ∂(G(x)ᵀλ + G_orth(x)ᵀλ_orth)/∂x at x^k is the
/// constraint forces' derivative at fixed multipliers: the joints' Hessian contractions
/// Σ λₖ ∇²Φₖ and, per body, δR ↦ δR Λ (its orthonormality force is R Λ). The constraint rows are
/// Newton's on Φ. Dividing Φ by β' is the scaling of Bottasso, Dopico & Trainelli (2008): the
/// matrix with H = 0 is the well-conditioned KKT matrix of forward dynamics at any h, which is
/// factored as usual; the term β' H, small against M at any step a body's motion is resolved at,
/// is brought in by GMRES on (I − β' S₀ H) with S₀ that factor's solve (one solve and one
/// product with H per Krylov vector), stopped when what it leaves is below the round-off of x.
/// Without it (NewtonHessian), H is left out and the iteration converges linearly, at about
/// β' |∇²Φ λ| / m: h² times the reactions' curvature over the mass. Left out either way, and
/// the reason the convergence is only nearly quadratic where they matter: the explicit forces'
/// Jacobians (∂f/∂x, ∂f/∂ẋ) and, in a compliant damper's row, the change of ġ = G(x) ẋ with x.
///
/// Force elements on the compliant path (joint and point spring-dampers, URDF damping) are rows
/// g(x) of the same system with the force λ = −k g − d ġ at t_{n+1}; linearized in ẍ_{n+1},
/// G u + D λ = G ẍ^k − D (k g^k + d ġ^k) with D = 1 / (k β' + d γ'), exact for a linear element,
/// so a stiff element costs a positive diagonal instead of a step limit (linear analysis: every
/// eigenvalue of the step map in the closed unit disc for all h²k and h d, and no energy gain
/// for a mode started at rest; one started with a velocity in a mode the step does not resolve
/// can gain energy transiently, as with any generalized-α start). Where the solver has no
/// compliant rows (the augmented path) those elements are explicit forces.
///
/// The stored a_n approximates ẍ(t_n + (α_m − α_f) h) (Arnold & Brüls), so a step of another
/// size h' starts from ẍ_n + (h'/h) (a_n − ẍ_n); the history is kept for a step that continues
/// from where the last one ended, or that starts again from where it started (the second half
/// of an error-control pair, a retry after a rejection), and a step from any other state starts
/// anew from forward dynamics.
///
/// @code
///   GeneralizedAlpha integrator(model);
///   for (int n = 0; n < 1000; ++n) integrator.Step(&state, 1e-3);
/// @endcode
class ORTHODYN_EXPORT GeneralizedAlpha final : public Integrator {
 public:
  /// @throws std::invalid_argument if ρ∞ is not in [0, 1], newton_tolerance is not positive or
  ///   max_newton_iterations is below 1.
  explicit GeneralizedAlpha(const Model& model, GeneralizedAlphaOptions options = {},
                            WorkspaceOptions workspace_options = {});
  ~GeneralizedAlpha() override;

  std::string_view name() const override { return "generalized-alpha"; }
  int order() const override { return 2; }
  const char* label() const override { return "generalized-α"; }
  const char* step_caller() const override { return "GeneralizedAlpha::Step()"; }

  /// Starts a new run: clears the stats, the initial energy and the acceleration history (the
  /// next step starts from forward dynamics), keeps the symbolic analysis.
  void Restart() override;

  const GeneralizedAlphaOptions& method_options() const { return options_; }
  Workspace& workspace() { return ws_; }

 private:
  // Where a step may start from: a state with its a and ẍ.
  struct HistoryPoint {
    Eigen::VectorXd x, xdot, a, xddot;
    double t = 0.0;
    double a_h = 0.0;  // the step a was formed at (0: a = ẍ, a fresh start)
    bool valid = false;
    bool Matches(const State& state) const;
  };

  void BeginRun(const State& state) override;
  bool TryStep(State* state, double h, const Eigen::VectorXd* extra_force,
               StepFailure* failure) override;
  /// a_n, ẍ_n and the first iterate of ẍ_{n+1} for a step of h from `state`: from the history
  /// if the state is one of its points, else from forward dynamics.
  void StartStep(const State& state, double h, const Eigen::VectorXd* extra_force);
  /// The largest row of the current residuals (and of the last change), in round-off floors;
  /// `rows_in_floors` gets the largest row alone.
  double ResidualInFloors(int* worst, double* rows_in_floors) const;
  std::string ElementOf(int worst) const;
  void FillNewtonFailure(int iterations, double in_floors, int worst, double residual, double t,
                         StepFailure* failure) const;
  std::int64_t NumFactorizations() const;

  GeneralizedAlphaOptions options_;
  Workspace ws_;
  std::int64_t factorizations_before_run_ = 0;
  double alpha_m_ = 0.0, alpha_f_ = 0.0, gamma_ = 0.0, beta_ = 0.0;

  int num_joint_rows_ = 0, num_compliant_rows_ = 0;
  bool solved_compliant_ = false;  // the compliant elements are rows here (else explicit forces)
  Eigen::VectorXd compliant_k_, compliant_d_, compliant_D_;  // per compliant row
  double compliance_h_ = 0.0;  // the h that compliant_D_ (set in the solver) was formed for

  HistoryPoint end_;                // where the last step ended
  Eigen::VectorXd end_prev_xddot_;  // ẍ at the start of the last step, for the predictor
  double end_prev_h_ = 0.0;         // that step's h (0: no predictor)
  HistoryPoint start_;              // where the last step started
  HistoryPoint step_;               // this step's start, a_n rescaled to its h

  State trial_;                         // the iterate (x^k, ẋ^k, t_{n+1})
  Eigen::VectorXd x_pred_, xdot_pred_;  // x^k = x_pred + β' ẍ^k, ẋ^k = ẋ_pred + γ' ẍ^k
  Eigen::VectorXd xddot_, xddot_next_;  // ẍ^k, ẍ^{k+1}
  Eigen::VectorXd g_dot_;               // G(x^k) ẋ^k (all rows; compliant rows used)
  Eigen::VectorXd g_xddot_;             // G(x^k) ẍ^k
  double change_ = 0.0;                 // β' max |ẍ^k − ẍ^{k−1}|
  Eigen::Index change_coordinate_ = 0;
  double change_floor_ = 0.0, orth_floor_ = 0.0;

  // Newton's constraint-Hessian term (newton_hessian)
  /// Replaces xddot_next_ (= u₀, solved with H = 0 from ẍ^k = xddot_) and ws_.mu by the solution
  /// with β' H; `floor` is the round-off of x below which a correction is not worth making.
  void AddHessianTerm(double beta_h, double floor);
  std::unique_ptr<internal::ConstraintHessian> hessian_;
  std::unique_ptr<internal::Gmres> gmres_;
  std::vector<Mat3> Lambda_;
  Eigen::VectorXd step_change_;      // u − ẍ^k
  Eigen::VectorXd hessian_product_;  // β' H times a vector
  Eigen::VectorXd response_;         // β' S₀ H (u₀ − ẍ^k), GMRES's right-hand side
  Eigen::VectorXd correction_;       // GMRES's solution w, u = u₀ + w
  Eigen::VectorXd newton_rhs_, mu_scratch_;
  Eigen::VectorXd zero_orth_, zero_joint_;
};

}  // namespace orthodyn
