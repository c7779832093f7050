// Pendulums: a thin rod whose N is singular, and the energy behaviour of a 10-link chain.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "orthodyn/core/invariants.h"
#include "orthodyn/core/joint_space.h"
#include "orthodyn/core/state.h"
#include "orthodyn/joints/registry.h"
#include "orthodyn/solvers/forward_dynamics.h"
#include "orthodyn/solvers/rattle.h"
#include "orthodyn/solvers/workspace.h"
#include "testing/scenes.h"

namespace orthodyn {
namespace {

constexpr double kG = 9.81;

// A thin rod of length L along its body x axis, hinged at its end (the body origin) by a revolute
// about z: J_G = diag(0, mL²/12, mL²/12) has a zero principal moment, so N is singular, but the
// spin about the rod's own axis is what the hinge forbids. The motion is the compound pendulum
// θ̈ = −(m g L/2) cos θ / (m L²/3), θ measured from the x axis, gravity along −y.
struct Rod {
  double m = 0.7, L = 1.3;
  Model model;
  Rod() : model(Build()) {}
  Model Build() const {
    ModelBuilder builder;
    const BodyIndex rod = builder.AddBody(
        Body("rod", m, Vec3(L / 2, 0, 0), Vec3(0.0, m * L * L / 12, m * L * L / 12).asDiagonal()));
    JointSpec spec;
    spec.name = "hinge";
    spec.type = "revolute";
    spec.bodies = {kWorld, rod};
    builder.AddJoint(JointRegistry::WithBuiltins().Create(spec));
    builder.SetGravity(Vec3(0, -kG, 0));
    return std::move(builder).Build();
  }
  double Acceleration(double theta) const {
    return -(m * kG * L / 2) * std::cos(theta) / (m * L * L / 3);
  }
};

TEST(ThinRod, SingularPseudoInertiaSwingsAsTheCompoundPendulum) {
  const Rod rod;
  ASSERT_THAT(rod.model.warnings(),
              ::testing::Contains(::testing::HasSubstr("zero principal moment")));
  const JointSpace space(rod.model);
  Workspace ws(rod.model);
  EXPECT_THAT(ws.solver_method(), ::testing::HasSubstr("augmented"));
  for (double theta : {-2.0, -0.4, 0.0, 0.9, 2.5}) {
    for (double rate : {0.0, 1.5, -3.0}) {
      State s(rod.model);
      space.SetState(Eigen::VectorXd::Constant(1, theta), Eigen::VectorXd::Constant(1, rate), &s);
      CalcForwardDynamics(rod.model, s, &ws);
      Eigen::VectorXd vdot;
      space.GetVelocityDerivatives(s, ws.xddot, &vdot);
      const double expected = rod.Acceleration(theta);
      EXPECT_NEAR(vdot(0), expected, 1e-10 * (1.0 + std::abs(expected)))
          << "θ = " << theta << ", θ̇ = " << rate;
    }
  }
}

// The trajectory converges at order 2 to the compound pendulum's (RK4 at a far smaller step).
TEST(ThinRod, TrajectoryConvergesAtOrderTwoToTheCompoundPendulum) {
  const Rod rod;
  const double t_end = 2.0, theta0 = 0.3;
  double theta = theta0, rate = 0.0;
  const double dt = 1e-4;
  for (int n = 0; n < std::lround(t_end / dt); ++n) {
    auto f = [&](double th, double w) { return std::array<double, 2>{w, rod.Acceleration(th)}; };
    const auto k1 = f(theta, rate);
    const auto k2 = f(theta + 0.5 * dt * k1[0], rate + 0.5 * dt * k1[1]);
    const auto k3 = f(theta + 0.5 * dt * k2[0], rate + 0.5 * dt * k2[1]);
    const auto k4 = f(theta + dt * k3[0], rate + dt * k3[1]);
    theta += dt / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0]);
    rate += dt / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1]);
  }
  const JointSpace space(rod.model);
  std::vector<double> errors;
  for (double h : {4e-3, 2e-3, 1e-3}) {
    State s(rod.model);
    space.SetState(Eigen::VectorXd::Constant(1, theta0), Eigen::VectorXd::Zero(1), &s);
    Rattle rattle(rod.model);
    for (long n = 0; n < std::lround(t_end / h); ++n) rattle.Step(&s, h);
    Eigen::VectorXd q;
    space.GetPositions(s, &q);
    errors.push_back(std::abs(q(0) - theta));
    EXPECT_LE(rattle.stats().max_position_residual, 1e-12);
  }
  for (size_t i = 1; i < errors.size(); ++i) {
    EXPECT_NEAR(std::log2(errors[i - 1] / errors[i]), 2.0, 0.15)
        << errors[i - 1] << " " << errors[i];
  }
}

// RATTLE is symplectic: the energy error of a 10-link pendulum oscillates without drift, so its
// maximum over [0, 100 s] is not much larger than over [0, 10 s].
TEST(TenLinkPendulum, EnergyErrorStaysBounded) {
  const int n = 10;
  const double L = 0.3, m = 0.5;
  ModelBuilder builder;
  const JointRegistry registry = JointRegistry::WithBuiltins();
  BodyIndex parent = kWorld;
  for (int i = 0; i < n; ++i) {
    const BodyIndex link =
        builder.AddBody(Body("link" + std::to_string(i), m, Vec3(L / 2, 0, 0),
                             Vec3(1e-4, m * L * L / 12, m * L * L / 12).asDiagonal()));
    JointSpec spec;
    spec.name = "j" + std::to_string(i);
    spec.type = "revolute";
    spec.bodies = {parent, link};
    if (parent != kWorld) spec.X_PJ.col(3) = Vec3(L, 0, 0);
    builder.AddJoint(registry.Create(spec));
    parent = link;
  }
  builder.SetGravity(Vec3(0, -kG, 0));
  const Model model = std::move(builder).Build();
  const JointSpace space(model);
  State s(model);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(n);
  // The first link 0.4 rad from hanging, the rest in line with it: a regular (quasi-periodic)
  // motion of all ten links. From chaotic starts (1 rad and more) the maximum keeps growing for a
  // while as the chain wanders into faster whipping states that h = 1e-3 resolves less well.
  q(0) = -M_PI / 2 + 0.4;
  space.SetState(q, Eigen::VectorXd::Zero(n), &s);
  const double E0 = *TotalEnergy(model, s);
  Rattle rattle(model);
  double worst_10 = 0.0, worst_100 = 0.0;
  for (int step = 1; step <= 100000; ++step) {
    rattle.Step(&s, 1e-3);
    const double error = std::abs(*TotalEnergy(model, s) - E0) / std::abs(E0);
    worst_100 = std::max(worst_100, error);
    if (step <= 10000) worst_10 = worst_100;
  }
  std::printf(
      "10-link pendulum: max relative energy error over [0, 10 s] %.3e, over [0, 100 s] "
      "%.3e\n",
      worst_10, worst_100);
  EXPECT_LT(worst_100, 2.0 * worst_10) << "[0,10]: " << worst_10 << "  [0,100]: " << worst_100;
  EXPECT_LE(rattle.stats().max_position_residual, 1e-12);
  EXPECT_LE(rattle.stats().max_velocity_residual, 1e-10);
}

}  // namespace
}  // namespace orthodyn
