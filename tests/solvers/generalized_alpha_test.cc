#include "orthodyn/solvers/generalized_alpha.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "orthodyn/core/error.h"
#include "orthodyn/core/invariants.h"
#include "orthodyn/core/joint_force_elements.h"
#include "orthodyn/core/joint_space.h"
#include "orthodyn/core/model.h"
#include "orthodyn/core/state.h"
#include "orthodyn/joints/registry.h"
#include "orthodyn/solvers/joint_inputs.h"
#include "orthodyn/solvers/kkt_structure.h"
#include "orthodyn/solvers/rattle.h"
#include "orthodyn/solvers/tangent_kkt_solver.h"
#include "testing/scenes.h"

namespace orthodyn {
namespace {

using ::testing::HasSubstr;

constexpr double kEpsilon = std::numeric_limits<double>::epsilon();

// A spatial pendulum of n links hanging from the world by revolute joints whose axes alternate
// between x and y, so that every link swings out of the plane of the one above it.
Model SpatialPendulum(int n) {
  const JointRegistry registry = JointRegistry::WithBuiltins();
  ModelBuilder builder;
  BodyIndex parent = kWorld;
  const double L = 0.5, m = 1.0;
  for (int i = 0; i < n; ++i) {
    const BodyIndex link =
        builder.AddBody(Body("link" + std::to_string(i), m, Vec3(0, 0, -L / 2),
                             Vec3(m * L * L / 12, m * L * L / 12, 2e-3).asDiagonal()));
    JointSpec spec;
    spec.name = "hinge" + std::to_string(i);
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

State SwingingPendulum(const Model& model) {
  const JointSpace space(model);
  State s(model);
  Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(space.num_positions(), 0.8, -0.5);
  Eigen::VectorXd v = Eigen::VectorXd::LinSpaced(space.num_velocities(), 0.0, 1.0);
  space.SetState(q, v, &s);
  return s;
}

struct Trajectory {
  Eigen::VectorXd x, xdot;
};

Trajectory RunTo(Integrator* integrator, State s, double t_end, double h) {
  const long steps = std::lround(t_end / h);
  for (long n = 0; n < steps; ++n) integrator->Step(&s, h);
  EXPECT_NEAR(s.t, t_end, 1e-9);
  return {s.x, s.xdot};
}

// Second order (Arnold & Brüls 2007): the global error at a fixed time falls by 4 per halving of
// h, in x and in the projected ẋ. The reference is RATTLE (another second-order method, so the
// test also checks that both converge to the same solution) at h/64 of the smallest step: its
// error is 64² times smaller than RATTLE's at that step, well below the smallest error measured
// here, so the observed slopes are those of generalized-α to about 1e-3.
TEST(GeneralizedAlpha, ConvergesAtOrderTwo) {
  const Model model = SpatialPendulum(2);
  const State start = SwingingPendulum(model);
  const double t_end = 1.0;
  const std::vector<double> steps = {4e-3, 2e-3, 1e-3, 5e-4};
  Rattle rattle(model);
  const Trajectory reference = RunTo(&rattle, start, t_end, steps.back() / 64);
  std::vector<double> x_errors, xdot_errors;
  for (double h : steps) {
    GeneralizedAlpha integrator(model);
    const Trajectory run = RunTo(&integrator, start, t_end, h);
    x_errors.push_back((run.x - reference.x).cwiseAbs().maxCoeff());
    xdot_errors.push_back((run.xdot - reference.xdot).cwiseAbs().maxCoeff());
    std::printf(
        "h = %g: |e_x| = %.3e, |e_xdot| = %.3e, Newton iterations per step %.2f, "
        "factorizations per step %.2f\n",
        h, x_errors.back(), xdot_errors.back(),
        static_cast<double>(integrator.stats().newton_iterations) /
            static_cast<double>(integrator.stats().steps),
        static_cast<double>(integrator.stats().numeric_factorizations) /
            static_cast<double>(integrator.stats().steps));
  }
  for (size_t i = 1; i < steps.size(); ++i) {
    const double x_order = std::log2(x_errors[i - 1] / x_errors[i]);
    const double xdot_order = std::log2(xdot_errors[i - 1] / xdot_errors[i]);
    std::printf("h = %g → %g: order %.3f in x, %.3f in ẋ\n", steps[i - 1], steps[i], x_order,
                xdot_order);
    EXPECT_NEAR(x_order, 2.0, 0.15) << "x, h = " << steps[i - 1] << " → " << steps[i];
    EXPECT_NEAR(xdot_order, 2.0, 0.15) << "ẋ, h = " << steps[i - 1] << " → " << steps[i];
  }
}

}  // namespace
}  // namespace orthodyn
