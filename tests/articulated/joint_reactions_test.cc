// Joint reaction wrenches from the multipliers.

#include "orthodyn/solvers/joint_reactions.h"

#include <gtest/gtest.h>

#include <random>

#include "orthodyn/core/joint_space.h"
#include "orthodyn/core/math.h"
#include "orthodyn/core/state.h"
#include "orthodyn/solvers/forward_dynamics.h"
#include "orthodyn/solvers/workspace.h"
#include "testing/chains.h"

namespace orthodyn {
namespace {

const Vec3 kGravity(0.0, 0.0, -9.81);

// A chain hanging straight down at rest: each joint carries the weight of everything below it.
TEST(JointReactions, HangingChainCarriesTheWeightBelow) {
  std::vector<testing::ChainLink> links(5);
  double masses[5] = {1.0, 0.5, 2.0, 0.7, 1.3};
  for (int i = 0; i < 5; ++i) {
    auto& link = links[static_cast<size_t>(i)];
    link.type = "revolute";
    link.reference_type = testing::ReferenceJoint::Type::kRevolute;
    link.axis = Vec3::UnitX();
    if (i > 0) link.p_PJ = Vec3(0, 0, -0.4);
    link.mass = masses[i];
    link.com = Vec3(0, 0, -0.2);
    link.inertia_G = Vec3(0.02, 0.02, 0.01).asDiagonal();
  }
  const Model model = testing::BuildChainModel(links, kGravity);
  const JointSpace space(model);
  State s(model);
  space.SetState(Eigen::VectorXd::Zero(5), Eigen::VectorXd::Zero(5), &s);
  Workspace ws(model);
  CalcForwardDynamics(model, s, &ws);
  std::vector<JointReaction> reactions;
  CalcJointReactions(model, s, ws, &reactions);
  double below = 0.0;
  for (int j = 4; j >= 0; --j) {
    below += masses[j];
    const Vec3 expected = -below * kGravity;
    EXPECT_LE((reactions[static_cast<size_t>(j)].force - expected).norm(), 1e-12 * expected.norm())
        << "joint " << j;
    EXPECT_LE(reactions[static_cast<size_t>(j)].torque.norm(), 1e-12 * expected.norm() * 0.4);
  }
}

// For a moving chain every body obeys Newton–Euler with the reactions of its joints (its own
// joint's on it, and minus those of its children's joints), gravity, and the accelerations.
TEST(JointReactions, NewtonEulerBalanceOfEveryBodyInAMovingChain) {
  std::mt19937 rng(31);
  const auto links =
      testing::RandomChain(6, {"revolute", "prismatic", "universal", "spherical"}, rng);
  const Model model = testing::BuildChainModel(links, kGravity);
  const JointSpace space(model);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd q(space.num_positions()), v(space.num_velocities());
  for (int i = 0; i < q.size(); ++i) q(i) = u(rng);
  for (int i = 0; i < v.size(); ++i) v(i) = 2 * u(rng);
  State s(model);
  space.SetState(q, v, &s);
  Workspace ws(model);
  CalcForwardDynamics(model, s, &ws);
  std::vector<JointReaction> r;
  CalcJointReactions(model, s, ws, &r);
  for (int b = 0; b < model.num_bodies(); ++b) {
    const BodyIndex body(b);
    const Body& bd = model.body(body);
    const Mat34 Xdd = Eigen::Map<const Mat34>(ws.xddot.data() + 12 * b);
    const Mat3 R = s.R(body);
    const Vec3 x_G = R * bd.com() + s.a(body);
    const Vec3 a_G = Xdd * Homogeneous(bd.com());
    const Vec3 w = s.AngularVelocityWorld(body);
    const Vec3 wdot = Vee(Xdd.leftCols<3>() * R.transpose());
    const Mat3 J = R * bd.inertia_G() * R.transpose();
    Vec3 force = bd.mass() * kGravity, torque = Vec3::Zero();
    auto add = [&](const JointReaction& jr, double sign) {
      force += sign * jr.force;
      torque += sign * (jr.torque + (jr.point - x_G).cross(jr.force));
    };
    add(r[static_cast<size_t>(b)], 1.0);                                       // its own joint
    if (b + 1 < model.num_bodies()) add(r[static_cast<size_t>(b) + 1], -1.0);  // its child's
    const Vec3 inertial_force = bd.mass() * a_G;
    const Vec3 inertial_torque = J * wdot + w.cross(J * w);
    const double scale = bd.mass() * kGravity.norm() + r[static_cast<size_t>(b)].force.norm();
    EXPECT_LE((force - inertial_force).norm(), 1e-9 * scale) << "body " << b;
    EXPECT_LE((torque - inertial_torque).norm(), 1e-9 * scale) << "body " << b;
  }
}

}  // namespace
}  // namespace orthodyn
