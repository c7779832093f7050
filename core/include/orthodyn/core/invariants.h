#pragma once

#include <optional>

#include "orthodyn/core/types.h"
#include "orthodyn/export.h"

namespace orthodyn {

class Model;
struct State;

/// T = Σ ½ tr(Ẋ N Ẋᵀ).
ORTHODYN_EXPORT double KineticEnergy(const Model& model, const State& state);
/// Σ V of the force elements, or nullopt when one of them is not conservative.
ORTHODYN_EXPORT std::optional<double> PotentialEnergy(const Model& model, const State& state);
/// T + V, or nullopt when energy is not defined for the model's forces.
ORTHODYN_EXPORT std::optional<double> TotalEnergy(const Model& model, const State& state);
/// Σ m (velocity of the centre of mass) = Σ Ẋ n, n the last column of N.
ORTHODYN_EXPORT Vec3 LinearMomentum(const Model& model, const State& state);
/// Angular momentum about the world origin, world axes: j(L) = Σ (Ẋ N Xᵀ − X N Ẋᵀ).
ORTHODYN_EXPORT Vec3 AngularMomentum(const Model& model, const State& state);

}  // namespace orthodyn
