#pragma once

// The cheap checks every solver entry point runs on every call (the full CheckState, which tests
// every rotation, runs once per run).

#include <Eigen/Core>

namespace orthodyn {

class Model;
struct State;

namespace internal {

/// @throws StateError from `caller` if x or ẋ does not have 12 entries per body of the model.
void CheckStateSizes(const Model& model, const State& state, const char* caller);

/// @throws std::invalid_argument from `caller` if a given extra force does not have 12 entries
///   per body.
void CheckExtraForceSize(const Model& model, const Eigen::VectorXd* extra_force,
                         const char* caller);

}  // namespace internal
}  // namespace orthodyn
