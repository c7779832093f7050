#include "orthodyn/joints/coordinate_coupling.h"

#include <fmt/format.h>

#include <cmath>
#include <optional>
#include <tuple>
#include <utility>

#include "orthodyn/core/error.h"
#include "orthodyn/core/model.h"

namespace orthodyn {
namespace {

constexpr int kMaxBodies = CoordinateCoupling::kMaxCoupledBodies;
constexpr int kMaxVelocities = 6;
// A sub-joint's velocity map, in storage of fixed capacity so that evaluation never allocates.
using SubMap = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor,
                             kMaxVelocities, kBodyCoords * kMaxBodies>;
using SubVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxVelocities, 1>;

const Joint& LookUp(const JointSpec& spec, const ModelBuilder& model, const char* role) {
  const std::string name = spec.StringAttribute(role);
  const std::optional<JointIndex> j = model.FindJoint(name);
  if (!j) {
    throw ModelError(
        fmt::format("{}: {} '{}' is not a joint of the model (add it before the "
                    "coupling)",
                    spec.Label(), role, name));
  }
  return model.joint(*j);
}

void CheckSide(const JointSpec& spec, const char* role, const Joint& joint, int coordinate) {
  if (joint.num_bodies() > kMaxBodies || joint.num_velocities() > kMaxVelocities) {
    throw ModelError(
        fmt::format("{}: the {} joint '{}' has {} bodies and {} velocities; a "
                    "coupling takes joints of at most {} bodies and {} velocities",
                    spec.Label(), role, joint.name(), joint.num_bodies(), joint.num_velocities(),
                    kMaxBodies, kMaxVelocities));
  }
  if (!joint.velocities_are_position_rates()) {
    throw ModelError(fmt::format(
        "{}: the {} joint '{}' ({}): its velocities are not the rates of its positions, which a "
        "coupling needs",
        spec.Label(), role, joint.name(), joint.type_name()));
  }
  if (coordinate < 0 || coordinate >= joint.num_positions()) {
    throw ModelError(fmt::format(
        "{}: the {} joint '{}' ({}) has {} positions; coordinate {} does "
        "not exist",
        spec.Label(), role, joint.name(), joint.type_name(), joint.num_positions(), coordinate));
  }
}

JointSpec WithBodies(JointSpec spec, const Joint& follower, const Joint& leader) {
  if (!spec.bodies.empty()) {
    throw ModelError(
        fmt::format("{}: a coupling's bodies are those of its two joints; leave them "
                    "empty",
                    spec.Label()));
  }
  for (const Joint* joint : {&follower, &leader}) {
    for (BodyIndex b : joint->bodies()) {
      bool seen = false;
      for (BodyIndex c : spec.bodies) seen = seen || c == b;
      if (!seen) spec.bodies.push_back(b);
    }
  }
  return spec;
}

int SlotOf(const std::vector<BodyIndex>& bodies, BodyIndex b) {
  for (size_t k = 0; k < bodies.size(); ++k) {
    if (bodies[k] == b) return static_cast<int>(k);
  }
  ORTHODYN_DEMAND(false);
  return -1;
}

// A sub-joint's input, pointing into the coupling's: the same time, reference positions and
// bodies, in the sub-joint's order.
struct SubInput {
  const double* x[kMaxBodies];
  const double* xdot[kMaxBodies];
  JointInput in;
  SubInput(const JointInput& outer, const Joint& joint, const int* slot) {
    for (int k = 0; k < joint.num_bodies(); ++k) {
      x[k] = outer.x[slot[k]];
      xdot[k] = outer.xdot != nullptr ? outer.xdot[slot[k]] : nullptr;
    }
    in.t = outer.t;
    in.x = x;
    in.xdot = outer.xdot != nullptr ? xdot : nullptr;
    in.reference_positions = outer.reference_positions;
  }
};

}  // namespace

std::unique_ptr<Joint> CoordinateCoupling::Create(const JointSpec& spec,
                                                  const ModelBuilder& model) {
  const Joint& follower = LookUp(spec, model, "follower");
  const Joint& leader = LookUp(spec, model, "leader");
  return std::make_unique<CoordinateCoupling>(
      spec, follower, spec.IntAttribute("follower_coordinate", 0), leader,
      spec.IntAttribute("leader_coordinate", 0), spec.DoubleAttribute("ratio", 1.0),
      spec.DoubleAttribute("offset", 0.0));
}

CoordinateCoupling::CoordinateCoupling(JointSpec spec, const Joint& follower,
                                       int follower_coordinate, const Joint& leader,
                                       int leader_coordinate, double ratio, double offset)
    : Joint(WithBodies(std::move(spec), follower, leader)), ratio_(ratio), offset_(offset) {
  CheckSide(this->spec(), "follower", follower, follower_coordinate);
  CheckSide(this->spec(), "leader", leader, leader_coordinate);
  if (&follower == &leader && follower_coordinate == leader_coordinate) {
    throw ModelError(fmt::format("{}: couples coordinate {} of joint '{}' to itself",
                                 this->spec().Label(), follower_coordinate, follower.name()));
  }
  if (!std::isfinite(ratio) || !std::isfinite(offset)) {
    throw ModelError(fmt::format("{}: ratio and offset must be finite (got {} and {})",
                                 this->spec().Label(), ratio, offset));
  }
  for (auto [side, joint, coordinate] : {std::tuple{&follower_, &follower, follower_coordinate},
                                         std::tuple{&leader_, &leader, leader_coordinate}}) {
    side->joint = joint;
    side->coordinate = coordinate;
    for (int k = 0; k < joint->num_bodies(); ++k) {
      side->slot[k] = SlotOf(bodies(), joint->bodies()[static_cast<size_t>(k)]);
    }
  }
}

void CoordinateCoupling::DoCalcResidual(const JointInput& in,
                                        Eigen::Ref<Eigen::VectorXd> phi) const {
  SubVector q_f(follower_.joint->num_positions()), q_l(leader_.joint->num_positions());
  follower_.joint->CalcPositions(SubInput(in, *follower_.joint, follower_.slot).in, q_f);
  leader_.joint->CalcPositions(SubInput(in, *leader_.joint, leader_.slot).in, q_l);
  phi(0) = q_f(follower_.coordinate) - ratio_ * q_l(leader_.coordinate) - offset_;
}

void CoordinateCoupling::DoCalcJacobian(const JointInput& in, Eigen::Ref<Eigen::MatrixXd> G) const {
  G.setZero();
  for (const auto& [side, factor] : {std::pair{&follower_, 1.0}, std::pair{&leader_, -ratio_}}) {
    const Joint& joint = *side->joint;
    SubMap V(joint.num_velocities(), kBodyCoords * joint.num_bodies());
    joint.CalcVelocityMap(SubInput(in, joint, side->slot).in, V);
    for (int k = 0; k < joint.num_bodies(); ++k) {
      G.middleCols<kBodyCoords>(kBodyCoords * side->slot[k]) +=
          factor * V.block<1, kBodyCoords>(side->coordinate, kBodyCoords * k);
    }
  }
}

void CoordinateCoupling::DoCalcGamma(const JointInput& in,
                                     Eigen::Ref<Eigen::VectorXd> gamma) const {
  // d/dt (V ẋ) = V ẍ + V̇ ẋ, so G ẍ = −(V̇_f ẋ − ratio V̇_l ẋ).
  gamma(0) = 0.0;
  for (const auto& [side, factor] : {std::pair{&follower_, 1.0}, std::pair{&leader_, -ratio_}}) {
    const Joint& joint = *side->joint;
    SubVector bias(joint.num_velocities());
    joint.CalcVelocityMapBias(SubInput(in, joint, side->slot).in, bias);
    gamma(0) -= factor * bias(side->coordinate);
  }
}

}  // namespace orthodyn
