#include "tabulated_joint_effort.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <utility>

#include "orthodyn/core/error.h"
#include "orthodyn/core/joint.h"
#include "orthodyn/core/model.h"
#include "orthodyn/core/state.h"
#include "orthodyn/core/world.h"

namespace orthodyn::internal {
namespace {

// Upper bounds that keep the velocity map on the stack: AddGeneralizedForce runs every step and
// allocates nothing. The built-in joints have at most 6 velocities and 2 bodies; CheckModel
// refuses a joint beyond these.
constexpr int kMaxBodies = 8;
constexpr int kMaxVelocities = 6;
using VelocityMap = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxVelocities,
                                  kBodyCoords * kMaxBodies>;
using Effort = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxVelocities, 1>;

}  // namespace

TabulatedJointEffort::TabulatedJointEffort(std::string name, JointIndex joint,
                                           std::vector<double> times, Eigen::MatrixXd values)
    : ForceElement(std::move(name)),
      joint_(joint),
      times_(std::move(times)),
      values_(std::move(values)) {
  if (times_.empty() || static_cast<Eigen::Index>(times_.size()) != values_.cols()) {
    throw ModelError(fmt::format("force element '{}': {} times for {} samples", this->name(),
                                 times_.size(), values_.cols()));
  }
  for (size_t k = 1; k < times_.size(); ++k) {
    if (!(times_[k] > times_[k - 1])) {
      throw ModelError(
          fmt::format("force element '{}': sample times must increase, got {} after {}",
                      this->name(), times_[k], times_[k - 1]));
    }
  }
  if (!values_.allFinite()) {
    throw ModelError(fmt::format("force element '{}': a value is not finite", this->name()));
  }
}

void TabulatedJointEffort::CheckModel(const Model& model) const {
  if (!joint_.is_valid() || joint_.value() >= model.num_joints()) {
    throw ModelError(
        fmt::format("force element '{}': unknown joint index {}", name(), joint_.value()));
  }
  const Joint& joint = model.joint(joint_);
  if (joint.num_velocities() == 0 || joint.num_velocities() != values_.rows() ||
      joint.num_velocities() > kMaxVelocities || joint.num_bodies() > kMaxBodies) {
    throw ModelError(fmt::format(
        "force element '{}': {} values per sample, joint '{}' has {} velocities (at most {}, on "
        "at most {} bodies)",
        name(), values_.rows(), joint.name(), joint.num_velocities(), kMaxVelocities, kMaxBodies));
  }
}

void TabulatedJointEffort::AddGeneralizedForce(const Model& model, const State& state,
                                               Eigen::Ref<Eigen::VectorXd> f) const {
  const Joint& joint = model.joint(joint_);
  // τ(t): the interval [t_k, t_k+1] that holds t, found by bisection
  Effort tau(values_.rows());
  const double t = state.t;
  if (t <= times_.front()) {
    tau = values_.col(0);
  } else if (t >= times_.back()) {
    tau = values_.col(values_.cols() - 1);
  } else {
    const auto upper = std::upper_bound(times_.begin(), times_.end(), t);
    const Eigen::Index k = static_cast<Eigen::Index>(upper - times_.begin()) - 1;
    const double s = (t - times_[static_cast<size_t>(k)]) /
                     (times_[static_cast<size_t>(k) + 1] - times_[static_cast<size_t>(k)]);
    tau = (1.0 - s) * values_.col(k) + s * values_.col(k + 1);
  }
  std::array<const double*, kMaxBodies> x{}, xdot{};
  for (int k = 0; k < joint.num_bodies(); ++k) {
    const BodyIndex b = joint.bodies()[static_cast<size_t>(k)];
    x[static_cast<size_t>(k)] =
        b == kWorld ? kWorldCoordinates : state.x.data() + kBodyCoords * b.value();
    xdot[static_cast<size_t>(k)] =
        b == kWorld ? kWorldVelocity : state.xdot.data() + kBodyCoords * b.value();
  }
  JointInput in;
  in.t = t;
  in.x = x.data();
  in.xdot = xdot.data();
  in.reference_positions =
      state.reference_positions.size() != 0 ? state.reference_positions.data() : nullptr;
  VelocityMap V(joint.num_velocities(), kBodyCoords * joint.num_bodies());
  joint.CalcVelocityMap(in, V);
  for (int k = 0; k < joint.num_bodies(); ++k) {
    const BodyIndex b = joint.bodies()[static_cast<size_t>(k)];
    if (b == kWorld) continue;
    f.segment<kBodyCoords>(kBodyCoords * b.value()).noalias() +=
        V.middleCols<kBodyCoords>(kBodyCoords * k).transpose() * tau;
  }
}

}  // namespace orthodyn::internal
