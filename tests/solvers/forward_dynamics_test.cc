#include "orthodyn/solvers/forward_dynamics.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>

#include "orthodyn/core/error.h"
#include "orthodyn/core/math.h"
#include "orthodyn/solvers/workspace.h"
#include "testing/scenes.h"

namespace orthodyn {
namespace {

// The paper's Lemma 2: for torque-free rotation about a fixed point at the body frame origin,
// Λ = (j(ω)² + j(ω̇)) K0, symmetric and negative semi-definite. ω̇ comes from Euler's equations
// J_A ω̇ = −ω × J_A ω, independently of the solver.
TEST(ForwardDynamics, LambdaOfTheTorqueFreeTopIsTheInternalStressOfLemma2) {
  std::mt19937 rng(42);
  ModelBuilder builder;
  const BodyIndex top =
      builder.AddBody(Body("top", 1.5, Vec3(0.1, 0.2, 0.05), Vec3(1.0, 2.0, 2.6).asDiagonal()));
  builder.AddJoint(testing::Spherical("pivot", kWorld, top, Vec3::Zero(), Vec3::Zero()));
  const Model model = std::move(builder).Build();
  WorkspaceOptions options;
  options.compute_lambda = true;
  Workspace ws(model, options);
  const Body& body = model.body(top);
  for (int trial = 0; trial < 10; ++trial) {
    State s(model);
    const Vec3 w = testing::RandomVector(rng, 3.0);
    s.SetBody(top, testing::RandomRotation(rng), Vec3::Zero(), w, Vec3::Zero(),
              VelocityFrame::kBodyAxes);
    CalcForwardDynamics(model, s, &ws);
    const Mat3& J = body.inertia_A();
    const Vec3 wdot = J.ldlt().solve(-w.cross(J * w));
    const Mat3 expected = (Skew(w) * Skew(w) + Skew(wdot)) * body.K0();
    const Mat3& Lambda = ws.Lambda[0];
    EXPECT_LE((Lambda - expected).norm(), 1e-10 * expected.norm()) << "trial " << trial;
    EXPECT_LE((Lambda - Lambda.transpose()).norm(), 1e-12 * Lambda.norm());
    const Vec3 eig =
        Eigen::SelfAdjointEigenSolver<Mat3>(0.5 * (Lambda + Lambda.transpose())).eigenvalues();
    EXPECT_LE(eig.maxCoeff(), 1e-12 * Lambda.norm());
  }
}

// The state is checked against the model on every call, not only the first: a State made for
// another model would otherwise be read out of bounds.
TEST(ForwardDynamics, RejectsAStateOfAnotherModelOnEveryCall) {
  const Model model = testing::HeavyTop();
  ModelBuilder two;
  two.AddBody(Body("a", 1.0, Vec3::Zero(), Mat3::Identity()));
  two.AddBody(Body("b", 1.0, Vec3::Zero(), Mat3::Identity()));
  const Model larger = std::move(two).Build();
  Workspace ws(model);
  CalcForwardDynamics(model, State(model), &ws);
  EXPECT_THAT([&] { CalcForwardDynamics(model, State(larger), &ws); },
              ::testing::ThrowsMessage<StateError>(::testing::HasSubstr(
                  "CalcForwardDynamics(): the state does not fit the model: x has 24 entries "
                  "and xdot 24, expected 12 each")));
  State short_velocity(model);
  short_velocity.xdot.resize(6);
  EXPECT_THROW(CalcForwardDynamics(model, short_velocity, &ws), StateError);
  const Eigen::VectorXd wrong_force = Eigen::VectorXd::Zero(5);
  EXPECT_THROW(CalcForwardDynamics(model, State(model), &ws, &wrong_force), std::invalid_argument);
}

}  // namespace
}  // namespace orthodyn
