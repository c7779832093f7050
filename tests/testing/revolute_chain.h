#pragma once

// A hanging chain of revolute links, shared by the benchmarks (Chain/*, Memory/Chain/*) and the
// batch tests.

#include <string>

#include "orthodyn/core/joint_space.h"
#include "orthodyn/core/model.h"
#include "orthodyn/core/state.h"
#include "orthodyn/joints/registry.h"

namespace orthodyn::testing {

// A hanging chain of n revolute links of length L and mass m (axial inertia `axial`), axes
// alternating between x and y so the chain is spatial. The cost per body should not grow with n:
// for a tree, S is the joint graph and a leaf-to-root elimination makes no fill (DESIGN §3).
inline Model RevoluteChain(int n, double L = 0.1, double m = 0.2, double axial = 1e-5) {
  ModelBuilder builder;
  const JointRegistry registry = JointRegistry::WithBuiltins();
  BodyIndex parent = kWorld;
  for (int i = 0; i < n; ++i) {
    const BodyIndex link =
        builder.AddBody(Body("link" + std::to_string(i), m, Vec3(0, 0, -L / 2),
                             Vec3(m * L * L / 12, m * L * L / 12, axial).asDiagonal()));
    JointSpec spec;
    spec.name = "j" + std::to_string(i);
    spec.type = "revolute";
    spec.bodies = {parent, link};
    if (parent != kWorld) spec.X_PJ.col(3) = Vec3(0, 0, -L);
    spec.axis = (i % 2 == 0) ? Vec3::UnitX() : Vec3::UnitY();
    builder.AddJoint(registry.Create(spec));
    parent = link;
  }
  builder.SetGravity(Vec3(0, 0, -9.81));
  return std::move(builder).Build();
}

inline State DisplacedChain(const Model& model) {
  const JointSpace space(model);
  State s(model);
  Eigen::VectorXd q = Eigen::VectorXd::Constant(space.num_positions(), 0.01);
  q(0) = 0.3;
  space.SetState(q, Eigen::VectorXd::Zero(space.num_velocities()), &s);
  return s;
}

}  // namespace orthodyn::testing
