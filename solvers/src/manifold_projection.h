#pragma once

// The projection of a state onto the position and velocity constraints in the mass metric:
// dopri5 after each accepted step, and every integrator for an initial state off the manifold.
// Private to solvers/.

#include <cstdint>

#include "orthodyn/solvers/integrator.h"
#include "orthodyn/solvers/workspace.h"

namespace orthodyn {

class Model;
struct State;

namespace internal {

/// Newton on Φ(x) = 0 with the correction of least M-norm, [M Gᵀ; G 0] [Δx; −λ] = [0; −Φ], the
/// matrix the one at the unprojected x (simplified Newton: a drift of the size of a local error
/// takes one or two corrections), until every row is at its round-off floor (within 4 floors, or
/// 64 once it stops falling); then ẋ ← the M-nearest velocity with G ẋ = 0 at the projected x.
/// `where` names the unprojected configuration in a factorization failure ("at the end of the
/// step"). Newton iterations are added to *newton_iterations.
/// @return false with `failure` (its t = t_start) when Newton does not converge within
///   max_iterations, a factorization fails or the result is not finite; *state is then
///   meaningless.
bool ProjectOntoConstraints(const Model& model, State* state, Workspace* ws, int max_iterations,
                            double t_start, StepFailure* failure, double* position_residual,
                            double* velocity_residual, std::int64_t* newton_iterations,
                            const char* where = "at the end of the step");

/// `failure` for a vector v that is not finite: the body of its first non-finite entry.
void FillNotFinite(const Model& model, const Eigen::VectorXd& v, double t, const char* what,
                   StepFailure* failure);

}  // namespace internal
}  // namespace orthodyn
