// Random spatial chains: the joint-space accelerations recovered from the maximal-coordinate KKT
// solution against the independent joint-space reference (composite-rigid-body mass matrix and
// recursive Newton–Euler bias), DESIGN §3 / issue acceptance.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "orthodyn/core/joint_space.h"
#include "orthodyn/core/state.h"
#include "orthodyn/solvers/forward_dynamics.h"
#include "orthodyn/solvers/workspace.h"
#include "testing/chains.h"

namespace orthodyn {
namespace {

const Vec3 kGravity(0.3, -1.0, -9.81);

// v̇ of the KKT path for joint-space (q, v, τ), through the library's own placement and read-back.
Eigen::VectorXd KktAcceleration(const Model& model, const Eigen::VectorXd& q,
                                const Eigen::VectorXd& v, const Eigen::VectorXd& tau) {
  const JointSpace space(model);
  State s(model);
  space.SetState(q, v, &s);
  CheckState(model, s);
  Eigen::VectorXd f = Eigen::VectorXd::Zero(model.num_coordinates());
  space.AddEffort(s, tau, f);
  Workspace ws(model);
  CalcForwardDynamics(model, s, &ws, &f);
  Eigen::VectorXd vdot;
  space.GetVelocityDerivatives(s, ws.xddot, &vdot);
  return vdot;
}

// Random q with rotation vectors well inside |φ| < π, where the spherical chart is regular.
Eigen::VectorXd RandomVector(int n, std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  Eigen::VectorXd x(n);
  for (int i = 0; i < n; ++i) x(i) = u(rng);
  return x;
}

class RandomChain : public ::testing::TestWithParam<int> {};

TEST_P(RandomChain, KktAccelerationsMatchTheJointSpaceReference) {
  const int n = GetParam();
  std::mt19937 rng(100 + n);
  const std::vector<std::string> types = {"revolute", "prismatic", "universal", "spherical"};
  double worst = 0.0;
  for (int trial = 0; trial < 5; ++trial) {
    const auto links = testing::RandomChain(n, types, rng);
    const Model model = testing::BuildChainModel(links, kGravity);
    const testing::ReferenceTree reference = testing::BuildChainReference(links, kGravity);
    const JointSpace space(model);
    ASSERT_EQ(space.num_positions(), reference.nq());
    ASSERT_EQ(space.num_velocities(), reference.nv());
    const Eigen::VectorXd q = RandomVector(reference.nq(), rng, 1.2);
    const Eigen::VectorXd v = RandomVector(reference.nv(), rng, 2.0);
    const Eigen::VectorXd tau = RandomVector(reference.nv(), rng, 5.0);
    const Eigen::VectorXd expected = reference.Acceleration(q, v, tau);
    const Eigen::VectorXd got = KktAcceleration(model, q, v, tau);
    // Both sides are exact algorithms; the difference is round-off amplified by the conditioning
    // of the joint-space mass matrix, well below 1e-9 for chains of this size.
    worst = std::max(worst, (got - expected).norm() / expected.norm());
    EXPECT_LE((got - expected).norm(), 1e-9 * expected.norm())
        << "n = " << n << ", trial " << trial << "\n got " << got.transpose() << "\n want "
        << expected.transpose();
    // The placement itself agrees with the reference's forward kinematics.
    State s(model);
    space.SetState(q, v, &s);
    for (int b = 0; b < n; ++b) {
      Mat3 R;
      Vec3 a;
      reference.BodyPose(q, b, &R, &a);
      EXPECT_LE((s.R(BodyIndex(b)) - R).norm(), 1e-12) << "body " << b;
      EXPECT_LE((s.a(BodyIndex(b)) - a).norm(), 1e-12 * (1.0 + a.norm())) << "body " << b;
    }
    Eigen::VectorXd q_back, v_back;
    space.GetPositions(s, &q_back);
    space.GetVelocities(s, &v_back);
    EXPECT_LE((q_back - q).norm(), 1e-12 * (1.0 + q.norm()));
    EXPECT_LE((v_back - v).norm(), 1e-12 * (1.0 + v.norm()));
  }
  std::printf("random chains, N = %d: largest relative difference to the reference %.3e\n", n,
              worst);
}

INSTANTIATE_TEST_SUITE_P(Sizes, RandomChain, ::testing::Values(1, 2, 5, 20));

// A link whose principal moments violate the triangle inequality (N indefinite) is, inside a
// chain, just another link.
TEST(RandomChainDegenerate, TriangleInequalityViolatedInsideAChain) {
  std::mt19937 rng(77);
  auto links = testing::RandomChain(6, {"revolute", "universal", "spherical"}, rng);
  const Mat3 axes = testing::RandomRotation(rng);
  links[3].inertia_G = axes * Vec3(0.1, 0.1, 0.5).asDiagonal() * axes.transpose();
  const Model model = testing::BuildChainModel(links, kGravity);
  ASSERT_THAT(model.warnings(), ::testing::Contains(::testing::HasSubstr("triangle inequality")));
  const testing::ReferenceTree reference = testing::BuildChainReference(links, kGravity);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd q = RandomVector(reference.nq(), rng, 1.2);
    const Eigen::VectorXd v = RandomVector(reference.nv(), rng, 2.0);
    const Eigen::VectorXd tau = RandomVector(reference.nv(), rng, 5.0);
    const Eigen::VectorXd expected = reference.Acceleration(q, v, tau);
    EXPECT_LE((KktAcceleration(model, q, v, tau) - expected).norm(), 1e-9 * expected.norm());
  }
}

}  // namespace
}  // namespace orthodyn
