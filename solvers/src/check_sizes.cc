#include "check_sizes.h"

#include <fmt/format.h>

#include <stdexcept>

#include "orthodyn/core/error.h"
#include "orthodyn/core/model.h"
#include "orthodyn/core/state.h"

namespace orthodyn::internal {

void CheckStateSizes(const Model& model, const State& state, const char* caller) {
  const Eigen::Index n = model.num_coordinates();
  if (state.x.size() == n && state.xdot.size() == n) return;
  throw StateError(fmt::format(
      "{}: the state does not fit the model: x has {} entries and xdot {}, expected {} each (12 "
      "per body, {} bodies); was it made for another model?",
      caller, state.x.size(), state.xdot.size(), n, model.num_bodies()));
}

void CheckExtraForceSize(const Model& model, const Eigen::VectorXd* extra_force,
                         const char* caller) {
  if (extra_force == nullptr || extra_force->size() == model.num_coordinates()) return;
  throw std::invalid_argument(fmt::format("{}: extra force has {} entries, expected {}", caller,
                                          extra_force->size(), model.num_coordinates()));
}

}  // namespace orthodyn::internal
