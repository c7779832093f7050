#pragma once

#include <Eigen/Core>

#include "orthodyn/export.h"

namespace orthodyn {

class Model;
struct State;
class Workspace;

/// Which force elements CalcGeneralizedForces evaluates.
enum class ForceSelection {
  kAll,
  /// Leaves out the elements on the compliant path (Model::is_compliant_element), whose forces an
  /// integrator with compliant rows solves for.
  kExplicitOnly,
};

/// f = Σ vec(F) of the model's force elements at the state (12 nb).
ORTHODYN_EXPORT void CalcGeneralizedForces(const Model& model, const State& state,
                                           Eigen::Ref<Eigen::VectorXd> f,
                                           ForceSelection selection = ForceSelection::kAll);

/// r = M v, i.e. vec(V N_b) per body: the generalized momentum of velocity v.
ORTHODYN_EXPORT void MultiplyMassMatrix(const Model& model, const Eigen::VectorXd& v,
                                        Eigen::Ref<Eigen::VectorXd> r);

/// Forward dynamics: solves Ẍ N = F + [R Λ | 0] + Gᵀμ with the constraints at acceleration level,
/// for the model's force elements (those `selection` takes) plus `extra_force` (12 nb,
/// generalized; may be null): a caller that evaluates the compliant elements itself (Robot, in
/// joint space) passes kExplicitOnly and adds their forces to extra_force. Writes
/// ws->xddot, ws->mu and, if ws->options().compute_lambda, ws->Lambda. Factors once.
/// @throws StateError if x or ẋ does not have 12 entries per body of `model` (checked every call).
/// @throws std::invalid_argument if `extra_force` has the wrong size.
/// @throws NumericalError if the joint-constraint matrix cannot be factored.
ORTHODYN_EXPORT void CalcForwardDynamics(const Model& model, const State& state, Workspace* ws,
                                         const Eigen::VectorXd* extra_force = nullptr,
                                         ForceSelection selection = ForceSelection::kAll);

}  // namespace orthodyn
