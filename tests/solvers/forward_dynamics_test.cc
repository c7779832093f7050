#include "orthodyn/solvers/forward_dynamics.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>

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

}  // namespace
}  // namespace orthodyn
