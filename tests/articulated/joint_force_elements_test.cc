// Joint efforts, joint spring-dampers and point-to-point spring-dampers.

#include "orthodyn/core/joint_force_elements.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>

#include "orthodyn/core/error.h"
#include "orthodyn/core/invariants.h"
#include "orthodyn/core/joint_space.h"
#include "orthodyn/core/state.h"
#include "orthodyn/solvers/forward_dynamics.h"
#include "orthodyn/solvers/rattle.h"
#include "orthodyn/solvers/workspace.h"
#include "testing/chains.h"

namespace orthodyn {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

Eigen::VectorXd JointAccelerations(const Model& model, const Eigen::VectorXd& q,
                                   const Eigen::VectorXd& v) {
  const JointSpace space(model);
  State s(model);
  space.SetState(q, v, &s);
  Workspace ws(model);
  CalcForwardDynamics(model, s, &ws);
  Eigen::VectorXd vdot;
  space.GetVelocityDerivatives(s, ws.xddot, &vdot);
  return vdot;
}

// Dampers on every joint of a random chain enter exactly as the reference's −d v.
TEST(JointSpringDamper, DampingMatchesTheReference) {
  std::mt19937 rng(12);
  auto links = testing::RandomChain(5, {"revolute", "prismatic", "universal"}, rng);
  for (auto& link : links) link.damping = 0.7;
  const Vec3 g(0, 0, -9.81);
  const Model model = testing::BuildChainModel(links, g);
  const testing::ReferenceTree reference = testing::BuildChainReference(links, g);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd q(reference.nq()), v(reference.nv());
  for (int i = 0; i < q.size(); ++i) q(i) = u(rng);
  for (int i = 0; i < v.size(); ++i) v(i) = 2 * u(rng);
  const Eigen::VectorXd expected = reference.Acceleration(q, v, Eigen::VectorXd::Zero(v.size()));
  EXPECT_LE((JointAccelerations(model, q, v) - expected).norm(), 1e-9 * expected.norm());
}

// One link on a revolute without gravity: I θ̈ = τ − k (θ − θ₀) − d θ̇ with I about the axis.
TEST(JointEffortAndSpring, SingleHingeObeysTheScalarEquation) {
  const double m = 2.0, k = 3.0, d = 0.4, tau = 1.5, rest = 0.2;
  const Vec3 c(0.3, 0.1, 0.0);
  const Mat3 J = Vec3(0.05, 0.07, 0.09).asDiagonal();
  ModelBuilder builder;
  const BodyIndex body = builder.AddBody(Body("arm", m, c, J));
  JointSpec spec;
  spec.name = "hinge";
  spec.type = "revolute";
  spec.bodies = {kWorld, body};
  const JointIndex hinge = builder.AddJoint(JointRegistry::WithBuiltins().Create(spec));
  builder.AddForceElement(
      std::make_unique<JointEffort>("motor", hinge, Eigen::VectorXd::Constant(1, tau)));
  builder.AddForceElement(std::make_unique<JointSpringDamper>("spring", hinge, k, d,
                                                              Eigen::VectorXd::Constant(1, rest)));
  const Model model = std::move(builder).Build();
  const double I = J(2, 2) + m * (c.x() * c.x() + c.y() * c.y());
  for (double theta : {-1.0, 0.2, 1.3}) {
    for (double rate : {0.0, 2.0}) {
      const double expected = (tau - k * (theta - rest) - d * rate) / I;
      const double got = JointAccelerations(model, Eigen::VectorXd::Constant(1, theta),
                                            Eigen::VectorXd::Constant(1, rate))(0);
      EXPECT_NEAR(got, expected, 1e-12 * (1.0 + std::abs(expected)));
    }
  }
}

// A ball hung from a world point by a spring-damper along its line, at its centre of mass:
// m a = m g − (k (L − L₀) + d L̇) n.
TEST(PointSpringDamper, ForceAlongTheLine) {
  const double m = 1.5, k = 40.0, d = 0.8, rest = 0.5;
  const Vec3 g(0, 0, -9.81), anchor(0.1, -0.2, 2.0);
  ModelBuilder builder;
  const BodyIndex ball = builder.AddBody(Body("ball", m, Vec3::Zero(), 0.01 * Mat3::Identity()));
  builder.AddForceElement(std::make_unique<PointSpringDamper>("spring", kWorld, anchor, ball,
                                                              Vec3::Zero(), k, d, rest));
  builder.SetGravity(g);
  const Model model = std::move(builder).Build();
  State s(model);
  const Vec3 x(0.4, 0.3, 1.1), v(0.2, -0.5, 0.3);
  s.SetBody(ball, Mat3::Identity(), x, Vec3::Zero(), v);
  Workspace ws(model);
  CalcForwardDynamics(model, s, &ws);
  const Vec3 delta = x - anchor;
  const Vec3 n = delta.normalized();
  const Vec3 expected = g - (k * (delta.norm() - rest) + d * n.dot(v)) / m * n;
  const Vec3 got = Eigen::Map<const Mat34>(ws.xddot.data()).col(3);
  EXPECT_LE((got - expected).norm(), 1e-13 * expected.norm());
}

// Without damping the spring is conservative and RATTLE keeps the total energy bounded.
TEST(PointSpringDamper, UndampedSpringConservesEnergy) {
  ModelBuilder builder;
  const BodyIndex ball =
      builder.AddBody(Body("ball", 1.0, Vec3(0.1, 0, 0), Vec3(0.01, 0.02, 0.03).asDiagonal()));
  builder.AddForceElement(std::make_unique<PointSpringDamper>("spring", kWorld, Vec3(0, 0, 1), ball,
                                                              Vec3(0.2, 0, 0), 30.0, 0.0, 0.4));
  builder.SetGravity(Vec3(0, 0, -9.81));
  const Model model = std::move(builder).Build();
  State s(model);
  s.SetBody(ball, Mat3::Identity(), Vec3(0.3, 0.1, 0.2), Vec3(1.0, -0.5, 2.0), Vec3(0.3, 0, 0));
  const double E0 = *TotalEnergy(model, s);
  Rattle rattle(model);
  double worst = 0.0;
  for (int n = 0; n < 5000; ++n) {
    rattle.Step(&s, 1e-3);
    worst = std::max(worst, std::abs(*TotalEnergy(model, s) - E0));
  }
  // Störmer–Verlet's energy error is O(h²) ω² E: about 1e-6 E for ω ≈ 6 rad/s, h = 1e-3.
  EXPECT_LE(worst, 1e-4 * std::abs(E0));
}

// With damping the second half kick uses ẋ_{n+1} + O(h²): the decay converges at order 2.
TEST(JointSpringDamper, DampedOscillatorConvergesAtOrderTwo) {
  const double m = 1.0, k = 25.0, d = 1.2;
  ModelBuilder builder;
  const BodyIndex slider = builder.AddBody(Body("slider", m, Vec3::Zero(), 0.1 * Mat3::Identity()));
  JointSpec spec;
  spec.name = "rail";
  spec.type = "prismatic";
  spec.bodies = {kWorld, slider};
  spec.axis = Vec3::UnitX();
  const JointIndex rail = builder.AddJoint(JointRegistry::WithBuiltins().Create(spec));
  builder.AddForceElement(
      std::make_unique<JointSpringDamper>("spring", rail, k, d, Eigen::VectorXd::Zero(1)));
  const Model model = std::move(builder).Build();
  // x(t) of m ẍ + d ẋ + k x = 0, x(0) = 1, ẋ(0) = 0 (underdamped).
  const double t_end = 2.0, zeta = d / (2 * m), wd = std::sqrt(k / m - zeta * zeta);
  const double exact =
      std::exp(-zeta * t_end) * (std::cos(wd * t_end) + zeta / wd * std::sin(wd * t_end));
  const JointSpace space(model);
  std::vector<double> errors;
  for (double h : {4e-3, 2e-3, 1e-3}) {
    State s(model);
    space.SetState(Eigen::VectorXd::Ones(1), Eigen::VectorXd::Zero(1), &s);
    Rattle rattle(model);
    for (long n = 0; n < std::lround(t_end / h); ++n) rattle.Step(&s, h);
    Eigen::VectorXd q;
    space.GetPositions(s, &q);
    errors.push_back(std::abs(q(0) - exact));
  }
  for (size_t i = 1; i < errors.size(); ++i) {
    EXPECT_NEAR(std::log2(errors[i - 1] / errors[i]), 2.0, 0.15)
        << errors[i - 1] << " " << errors[i];
  }
}

TEST(JointForceElements, RejectAMismatchedJoint) {
  ModelBuilder builder;
  const BodyIndex body = builder.AddBody(Body("b", 1.0, Vec3::Zero(), Mat3::Identity()));
  JointSpec spec;
  spec.name = "hinge";
  spec.type = "revolute";
  spec.bodies = {kWorld, body};
  const JointIndex hinge = builder.AddJoint(JointRegistry::WithBuiltins().Create(spec));
  builder.AddForceElement(
      std::make_unique<JointEffort>("motor", hinge, Eigen::VectorXd::Constant(2, 1.0)));
  EXPECT_THAT([&] { std::move(builder).Build(); },
              ThrowsMessage<ModelError>(HasSubstr(
                  "force element 'motor': the effort has 2 entries, joint 'hinge' has 1")));
}

}  // namespace
}  // namespace orthodyn
