// An initial state off the constraint manifold (IntegratorOptions::project_initial_state): the
// first step projects it onto the position and velocity constraints in the mass metric and
// reports the corrections; a state on the manifold is left exactly as it is.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "orthodyn/core/error.h"
#include "orthodyn/core/math.h"
#include "orthodyn/core/model.h"
#include "orthodyn/solvers/integrator.h"
#include "testing/constraint_residuals.h"
#include "testing/scenes.h"

namespace orthodyn {
namespace {

// A double spherical pendulum: two 1 m rods, the second hanging from the tip of the first.
Model DoublePendulum() {
  ModelBuilder builder;
  const Mat3 J = Vec3(0.09, 0.09, 0.01).asDiagonal();
  const BodyIndex upper = builder.AddBody(Body("upper", 1.0, Vec3(0, 0, -0.5), J));
  const BodyIndex lower = builder.AddBody(Body("lower", 2.0, Vec3(0, 0, -0.5), J));
  builder.AddJoint(testing::Spherical("shoulder", kWorld, upper, Vec3::Zero(), Vec3::Zero()));
  builder.AddJoint(testing::Spherical("elbow", upper, lower, Vec3(0, 0, -1), Vec3::Zero()));
  builder.SetGravity(Vec3(0, 0, -9.81));
  return std::move(builder).Build();
}

// On the manifold: the upper rod tilted, the lower hanging from its tip, both turning.
State OnTheManifold(const Model& model) {
  State s(model);
  const Mat3 R_upper = ExpSkew(Vec3(0.4, 0.1, 0.0));
  const Vec3 omega(0.5, -1.0, 0.2);
  s.SetBody(BodyIndex(0), R_upper, Vec3::Zero(), omega, Vec3::Zero(), VelocityFrame::kWorldAxes);
  const Vec3 tip = R_upper * Vec3(0, 0, -1);
  s.SetBody(BodyIndex(1), ExpSkew(Vec3(-0.2, 0.3, 0.1)), tip, Vec3(0.1, 0.2, -0.3),
            omega.cross(tip), VelocityFrame::kWorldAxes);
  return s;
}

// The case: rotations off by 1e-3 (R no longer orthonormal), the elbow apart by 1 mm, a
// velocity that pulls the joint apart. One step from there ends on the manifold to round-off,
// and the corrections reported are of the size of the offsets.
TEST(InitialProjection, AStateOffTheManifoldIsProjectedAndTheCorrectionReported) {
  const Model model = DoublePendulum();
  State s = OnTheManifold(model);
  s.X(BodyIndex(0)).leftCols<3>() += 1e-3 * Mat3::Ones();
  s.X(BodyIndex(1)).col(3) += Vec3(1e-3, 0.0, 0.0);
  s.Xdot(BodyIndex(1)).col(3) += Vec3(0.0, 0.05, 0.0);
  const testing::ConstraintResidualsAt before = testing::ConstraintResiduals(model, s);
  ASSERT_GT(before.position, 5e-4);
  for (const std::string name : {"rattle", "generalized-alpha", "dopri5"}) {
    State run = s;
    const std::unique_ptr<Integrator> integrator = MakeIntegrator(name, model);
    integrator->Step(&run, 1e-3);
    const IntegratorStats& stats = integrator->stats();
    EXPECT_NEAR(stats.initial_position_residual, before.position, 1e-15) << name;
    EXPECT_GT(stats.initial_position_correction, 2e-4) << name;
    EXPECT_LT(stats.initial_position_correction, 3e-3) << name;
    EXPECT_GT(stats.initial_velocity_correction, 1e-2) << name;
    EXPECT_LT(stats.initial_velocity_correction, 0.1) << name;
    const testing::ConstraintResidualsAt after = testing::ConstraintResiduals(model, run);
    EXPECT_LT(after.position, 1e-13) << name;
    EXPECT_LT(after.velocity, 1e-10) << name;
  }
}

// The correction is the least in the mass metric: moving the heavy lower rod costs twice the
// light upper one, so a gap closed by translations alone is closed a third by the lower rod
// and two thirds by the upper (δa_lower = −g/3, δa_upper = 2g/3 at the elbow, to first order),
// here a 1 mm gap along the upper rod's axis, which the shoulder cannot take up.
TEST(InitialProjection, TheCorrectionIsTheLeastInTheMassMetric) {
  ModelBuilder builder;
  const BodyIndex a = builder.AddBody(Body("light", 1.0, Vec3::Zero(), Mat3::Identity()));
  const BodyIndex b = builder.AddBody(Body("heavy", 2.0, Vec3::Zero(), Mat3::Identity()));
  // two particles-like free bodies joined at their origins (free of the world)
  builder.AddJoint(testing::Spherical("joint", a, b, Vec3::Zero(), Vec3::Zero()));
  const Model model = std::move(builder).Build();
  State s(model);
  s.X(b).col(3) = Vec3(3e-3, 0.0, 0.0);  // the joint 3 mm apart
  const std::unique_ptr<Integrator> integrator = MakeIntegrator("rattle", model);
  const State start = s;
  integrator->Step(&s, 1e-6);
  // each body's origin moved toward the other in inverse proportion to its mass (the step of 1 µs
  // at rest moves nothing else: below 1e-12)
  EXPECT_NEAR(s.a(a).x() - start.a(a).x(), 2e-3, 1e-9);
  EXPECT_NEAR(s.a(b).x() - start.a(b).x(), -1e-3, 1e-9);
  EXPECT_NEAR(integrator->stats().initial_position_correction, 2e-3, 1e-9);
}

TEST(InitialProjection, AStateOnTheManifoldIsLeftAsItIs) {
  const Model model = DoublePendulum();
  const State s = OnTheManifold(model);
  State with = s, without = s;
  const std::unique_ptr<Integrator> projecting = MakeIntegrator("rattle", model);
  IntegratorOptions off;
  off.project_initial_state = false;
  const std::unique_ptr<Integrator> plain = MakeIntegrator("rattle", model, off);
  projecting->Step(&with, 1e-3);
  plain->Step(&without, 1e-3);
  EXPECT_EQ(with.x, without.x);
  EXPECT_EQ(with.xdot, without.xdot);
  EXPECT_EQ(projecting->stats().initial_position_correction, 0.0);
  EXPECT_EQ(projecting->stats().initial_velocity_correction, 0.0);
}

// Without the projection a rotation off by 1e-3 is refused, naming the body.
TEST(InitialProjection, SwitchedOffARotationOffTheManifoldIsRefused) {
  const Model model = DoublePendulum();
  State s = OnTheManifold(model);
  s.X(BodyIndex(0)).leftCols<3>() += 1e-3 * Mat3::Ones();
  IntegratorOptions off;
  off.project_initial_state = false;
  const std::unique_ptr<Integrator> plain = MakeIntegrator("rattle", model, off);
  EXPECT_THAT([&] { plain->Step(&s, 1e-3); },
              ::testing::ThrowsMessage<StateError>(::testing::HasSubstr("body 'upper'")));
}

}  // namespace
}  // namespace orthodyn
