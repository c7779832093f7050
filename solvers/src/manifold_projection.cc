#include "manifold_projection.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "orthodyn/core/error.h"
#include "orthodyn/core/model.h"
#include "orthodyn/solvers/forward_dynamics.h"
#include "orthodyn/solvers/joint_inputs.h"
#include "solver_scratch.h"
#include "step_residuals.h"

namespace orthodyn::internal {
namespace {

constexpr double kEpsilon = std::numeric_limits<double>::epsilon();
// Round-off floor of an orthonormality row r_kᵀr_l − δ_kl: ε |G_i| |x| with |G_i| |x| ≤ 2.
constexpr double kOrthonormalityFloor = 2.0 * kEpsilon;
// The projection's stopping rule, RattleOptions' defaults: converged within 4 floors; within 64
// (the bound on the evaluation error of a row's sum) once it has stopped falling.
constexpr double kRoundoffFloors = 4.0;
constexpr double kStagnationFloors = 64.0;

}  // namespace

void FillNotFinite(const Model& model, const Eigen::VectorXd& v, double t, const char* what,
                   StepFailure* failure) {
  Eigen::Index first = 0;
  while (first < v.size() && std::isfinite(v(first))) ++first;
  failure->kind = StepFailure::Kind::kNotFinite;
  failure->t = t;
  failure->element = model.BodyLabel(BodyIndex(static_cast<int>(first / kBodyCoords)));
  failure->what = fmt::format("{} not finite (first at {})", what, failure->element);
}

bool ProjectOntoConstraints(const Model& model, State* state, Workspace* ws, int max_iterations,
                            double t_start, StepFailure* failure, double* position_residual,
                            double* velocity_residual, std::int64_t* newton_iterations,
                            const char* where) {
  SolverScratch& w = ws->scratch();
  State& s = *state;
  auto factor = [&](const char* at) {
    w.inputs.Bind(s.x, nullptr, s.t, &s.reference_positions);
    try {
      w.kkt.Factorize(s.x, w.inputs, s.t);
    } catch (const NumericalError& e) {
      w.x_factored.setConstant(std::numeric_limits<double>::quiet_NaN());
      failure->kind = StepFailure::Kind::kFactorization;
      failure->t = t_start;
      failure->element = e.element();
      failure->what = fmt::format("the factorization {} failed: {}", at, e.what());
      return false;
    }
    w.x_factored = s.x;
    return true;
  };
  // After the last stage the factor is at the end point already.
  if (w.x_factored != s.x && !factor(where)) return false;

  // Round-off floors of the joint rows (RattleOptions): ε (|G_i| |x| + max(1, max |x|)), with G
  // at the unprojected end: the correction changes them only in their last digits.
  w.kkt.MultiplyAbsJointJacobian(s.x, w.phi_floor);
  w.phi_floor = kEpsilon * (w.phi_floor.array() + std::max(1.0, MaxAbs(s.x))).matrix();
  // Simplified Newton with the matrix at the unprojected end, where the first correction is the
  // full Newton step: the drift is of the size of the local error, so one or two corrections
  // reach round-off.
  int iterations = 0;
  double in_floors = 0.0, one_ago = 0.0, two_ago = 0.0;
  int worst_row = 0;
  for (;;) {
    w.inputs.Bind(s.x, nullptr, s.t, &s.reference_positions);
    CalcOrthonormalityResiduals(s.x, w.phi_orth);
    CalcJointResiduals(model, w.inputs, w.phi_joint);
    two_ago = one_ago;
    one_ago = in_floors;
    in_floors =
        ResidualInFloors(w.phi_orth, kOrthonormalityFloor, w.phi_joint, w.phi_floor, &worst_row);
    if (in_floors <= kRoundoffFloors) break;
    if (iterations >= 2 && in_floors > 0.25 * two_ago && in_floors <= kStagnationFloors) break;
    if (iterations >= max_iterations || !std::isfinite(in_floors)) {
      const int n_orth = static_cast<int>(w.phi_orth.size());
      failure->kind = StepFailure::Kind::kNewton;
      failure->t = t_start;
      failure->iterations = iterations;
      failure->residual = std::max(MaxAbs(w.phi_orth), MaxAbs(w.phi_joint));
      failure->element =
          worst_row >= n_orth
              ? model.RowGroupLabel(
                    w.kkt.structure().row_joint[static_cast<size_t>(worst_row - n_orth)])
              : fmt::format("body '{}' (orthonormality of R)",
                            model.body(BodyIndex(worst_row / kOrthonormalityRows)).name());
      failure->what = fmt::format(
          "the projection onto the position constraints did not converge in {} iterations "
          "(max |Φ| = {:.3g}; worst row at {}: {:.3g} times its round-off floor)",
          iterations, failure->residual, failure->element, in_floors);
      *newton_iterations += iterations;
      return false;
    }
    // [M Gᵀ; G 0] [Δx; −λ] = [0; −Φ]: the correction of least M-norm.
    w.rhs.setZero();
    w.s_orth = -w.phi_orth;
    w.s_joint = -w.phi_joint;
    w.kkt.Solve(w.rhs, w.s_orth, w.s_joint, &w.du, &ws->mu);
    s.x += w.du;
    ++iterations;
  }
  *newton_iterations += iterations;
  *position_residual = std::max(MaxAbs(w.phi_orth), MaxAbs(w.phi_joint));

  // Velocities: [M Gᵀ; G 0] [ẋ'; −λ] = [M ẋ; 0], with G at the projected positions.
  if (iterations > 0 && !factor("of the projected positions")) return false;
  MultiplyMassMatrix(model, s.xdot, w.rhs);
  w.s_orth.setZero();
  w.s_joint.setZero();
  w.kkt.Solve(w.rhs, w.s_orth, w.s_joint, &w.u, &ws->mu);
  if (!w.u.allFinite()) {
    FillNotFinite(model, w.u, t_start, "the projected velocities at the end of the step are",
                  failure);
    return false;
  }
  s.xdot = w.u;
  w.kkt.MultiplyJointJacobian(s.xdot, w.phi_joint);
  *velocity_residual = std::max(MaxAbs(w.phi_joint), OrthonormalityVelocityResidual(s));
  return true;
}

}  // namespace orthodyn::internal
