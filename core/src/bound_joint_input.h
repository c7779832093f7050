#pragma once

// A JointInput for one joint pointing into a State, on the stack: used by the code in core/ that
// evaluates single joints outside the solver (joint-space view, joint force elements). Private.

#include <array>

#include "orthodyn/core/error.h"
#include "orthodyn/core/joint.h"
#include "orthodyn/core/state.h"
#include "orthodyn/core/world.h"

namespace orthodyn::internal {

inline constexpr int kMaxJointBodies = 8;
inline constexpr int kMaxJointVelocities = 6;

/// nv × 12 nb with fixed upper bounds, so that it lives on the stack.
using VelocityMap = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxJointVelocities,
                                  kBodyCoords * kMaxJointBodies>;
using JointVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxJointVelocities, 1>;
using JointBodiesVector =
    Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kBodyCoords * kMaxJointBodies, 1>;

struct BoundInput {
  std::array<const double*, kMaxJointBodies> x{}, xdot{};
  JointInput in;
  BoundInput(const Joint& joint, const State& state) {
    ORTHODYN_DEMAND(joint.num_bodies() <= kMaxJointBodies);
    for (int k = 0; k < joint.num_bodies(); ++k) {
      const BodyIndex b = joint.bodies()[static_cast<size_t>(k)];
      x[static_cast<size_t>(k)] =
          b == kWorld ? kWorldCoordinates : state.x.data() + kBodyCoords * b.value();
      xdot[static_cast<size_t>(k)] =
          b == kWorld ? kWorldVelocity : state.xdot.data() + kBodyCoords * b.value();
    }
    in.t = state.t;
    in.x = x.data();
    in.xdot = xdot.data();
    in.reference_positions =
        state.reference_positions.size() != 0 ? state.reference_positions.data() : nullptr;
  }
};

/// The joint's bodies' entries of a stacked vector (12 per body; the world's are zero).
inline JointBodiesVector GatherBodies(const Joint& joint, const Eigen::VectorXd& all) {
  JointBodiesVector out(kBodyCoords * joint.num_bodies());
  for (int k = 0; k < joint.num_bodies(); ++k) {
    const BodyIndex b = joint.bodies()[static_cast<size_t>(k)];
    if (b == kWorld) {
      out.segment<kBodyCoords>(kBodyCoords * k).setZero();
    } else {
      out.segment<kBodyCoords>(kBodyCoords * k) = all.segment<kBodyCoords>(kBodyCoords * b.value());
    }
  }
  return out;
}

/// f += Vᵀ τ on the joint's moving bodies.
inline void ScatterEffort(const Joint& joint, const VelocityMap& V,
                          const Eigen::Ref<const Eigen::VectorXd>& tau,
                          Eigen::Ref<Eigen::VectorXd> f) {
  for (int k = 0; k < joint.num_bodies(); ++k) {
    const BodyIndex b = joint.bodies()[static_cast<size_t>(k)];
    if (b == kWorld) continue;
    f.segment<kBodyCoords>(kBodyCoords * b.value()).noalias() +=
        V.middleCols<kBodyCoords>(kBodyCoords * k).transpose() * tau;
  }
}

}  // namespace orthodyn::internal
