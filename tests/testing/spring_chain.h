#pragma once

// The stiff chain of the stiff-elements tests: bodies hanging from the world by prismatic joints
// along z, each joint a spring-damper at rest length 0 (shared by the RATTLE and generalized-α
// tests).

#include <memory>
#include <string>

#include "orthodyn/core/joint_force_elements.h"
#include "orthodyn/core/joint_space.h"
#include "orthodyn/core/model.h"
#include "orthodyn/core/state.h"
#include "orthodyn/joints/registry.h"

namespace orthodyn::testing {

inline constexpr int kSpringChainBodies = 10;

/// kSpringChainBodies bodies of mass m, 1 m apart, each joint a spring-damper (k, d) on `path`.
inline Model SpringChain(double k, double d, double m, ForcePath path = ForcePath::kCompliant) {
  ModelBuilder builder;
  const JointRegistry registry = JointRegistry::WithBuiltins();
  BodyIndex parent = kWorld;
  for (int i = 0; i < kSpringChainBodies; ++i) {
    const BodyIndex body = builder.AddBody(
        Body("b" + std::to_string(i), m, Vec3::Zero(), Vec3::Constant(0.01 * m).asDiagonal()));
    JointSpec spec;
    spec.name = "slider" + std::to_string(i);
    spec.type = "prismatic";
    spec.bodies = {parent, body};
    spec.X_PJ.col(3) = Vec3(0, 0, -1.0);
    spec.axis = Vec3::UnitZ();
    const JointIndex joint = builder.AddJoint(registry.Create(spec));
    builder.AddForceElement(std::make_unique<JointSpringDamper>(
        "spring" + std::to_string(i), joint, k, d, Eigen::VectorXd::Zero(1), path));
    parent = body;
  }
  builder.SetGravity(Vec3(0, 0, -9.81));
  return std::move(builder).Build();
}

/// Every spring stretched by 1 cm, at rest.
inline State StretchedSpringChain(const Model& model) {
  const JointSpace space(model);
  State state(model);
  space.SetState(Eigen::VectorXd::Constant(space.num_positions(), 0.01),
                 Eigen::VectorXd::Zero(space.num_velocities()), &state);
  return state;
}

}  // namespace orthodyn::testing
