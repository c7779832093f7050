// Joint angles continuous over turns: State::reference_positions, read through JointSpace, the
// joint force elements and the coupling row.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "orthodyn/core/joint_force_elements.h"
#include "orthodyn/core/joint_space.h"
#include "orthodyn/core/model.h"
#include "orthodyn/core/state.h"
#include "orthodyn/joints/registry.h"
#include "orthodyn/solvers/rattle.h"

namespace orthodyn {
namespace {

constexpr double kTwoPi = 2.0 * 3.14159265358979323846;

const JointRegistry& Registry() {
  static const JointRegistry registry = JointRegistry::WithBuiltins();
  return registry;
}

// A wheel: centre of mass on its axle, so without gravity it spins at constant rate.
Body Wheel(const std::string& name, double axial = 1.0) {
  return Body(name, 2.0, Vec3::Zero(), Vec3(0.6, 0.6, axial).asDiagonal());
}

JointIndex AddHinge(ModelBuilder* builder, const std::string& name, BodyIndex child,
                    const Vec3& at) {
  JointSpec spec;
  spec.name = name;
  spec.type = "revolute";
  spec.bodies = {kWorld, child};
  spec.X_PJ.col(3) = at;
  return builder->AddJoint(Registry().Create(spec));
}

TEST(UnwrapAngle, NearestToTheReference) {
  EXPECT_DOUBLE_EQ(UnwrapAngle(-2.2831853071795862, 4.0), 4.0);
  EXPECT_DOUBLE_EQ(UnwrapAngle(0.1, 10 * kTwoPi), 10 * kTwoPi + 0.1);
  EXPECT_DOUBLE_EQ(UnwrapAngle(3.1, -3.1), 3.1 - kTwoPi);
  EXPECT_DOUBLE_EQ(UnwrapAngle(0.5, 0.0), 0.5);
}

// Every joint type with an angle gives back the q it was placed with, however many turns, and
// leaves its lengths alone.
TEST(ContinuousAngles, EveryAngleRoundTripsThroughTheBodies) {
  struct Case {
    const char* type;
    Eigen::VectorXd q;
  };
  const Case cases[] = {
      {"revolute", (Eigen::VectorXd(1) << 4.0).finished()},
      {"continuous", (Eigen::VectorXd(1) << -61.3).finished()},
      {"cylindrical", (Eigen::VectorXd(2) << 25.0, 3.7).finished()},
      {"universal", (Eigen::VectorXd(2) << 7.5, -9.0).finished()},
      {"planar", (Eigen::VectorXd(3) << 4.0, -5.0, 44.0).finished()},
  };
  for (const Case& c : cases) {
    ModelBuilder builder;
    const BodyIndex b = builder.AddBody(Wheel("wheel"));
    JointSpec spec;
    spec.name = "j";
    spec.type = c.type;
    spec.bodies = {kWorld, b};
    spec.axis = Vec3(0.3, -0.2, 0.9).normalized();
    builder.AddJoint(Registry().Create(spec));
    const Model model = std::move(builder).Build();
    const JointSpace space(model);
    State s(model);
    space.SetState(c.q, Eigen::VectorXd::Zero(c.q.size()), &s);
    Eigen::VectorXd q;
    space.GetPositions(s, &q);
    // Reading back is exact up to the round-off of placing and reading the rotation: a few ε
    // times the size of the angle.
    EXPECT_LT((q - c.q).cwiseAbs().maxCoeff(), 1e-13 * (1.0 + c.q.cwiseAbs().maxCoeff()))
        << c.type << ": got " << q.transpose();
  }
}

// A wheel spun at one turn per second for 10 s: its angle counts the turns.
TEST(ContinuousAngles, ASpinningWheelReportsTenTurns) {
  ModelBuilder builder;
  const BodyIndex wheel = builder.AddBody(Wheel("wheel"));
  AddHinge(&builder, "axle", wheel, Vec3::Zero());
  const Model model = std::move(builder).Build();
  const JointSpace space(model);
  State s(model);
  space.SetState(Eigen::VectorXd::Zero(1), Eigen::VectorXd::Constant(1, kTwoPi), &s);
  Rattle rattle(model);
  const double h = 1e-3;
  double previous = 0.0;
  Eigen::VectorXd q;
  for (int n = 0; n < 10000; ++n) {
    rattle.Step(&s, h);
    space.GetPositions(s, &q);
    ASSERT_GT(q(0), previous) << "the angle must grow steadily, step " << n;
    ASSERT_LT(q(0) - previous, 2.0 * kTwoPi * h) << "no jump of 2π, step " << n;
    previous = q(0);
  }
  // A torque-free spin about a principal axis keeps its rate; RATTLE's phase error is O(h²), here
  // (ωh)²/6 relative = 6.6e-6, so 4.1e-4 rad after 20π: allow 1e-3.
  std::printf("  wheel after 10 s: q = %.12f (10 turns = %.12f)\n", q(0), 10 * kTwoPi);
  EXPECT_NEAR(q(0), 10 * kTwoPi, 1e-3);
}

// A joint spring with rest angle 3 rad swings its wheel through π and back: the element's
// torque −k (q − q₀) follows q smoothly (with angles in (−π, π] it would jump by 2πk there), and
// the spring's energy is conserved as RATTLE conserves it.
TEST(ContinuousAngles, ASpringDrivenThroughPiHasASmoothForce) {
  const double k = 1.0, rest = 3.0;
  ModelBuilder builder;
  const BodyIndex wheel = builder.AddBody(Wheel("wheel"));
  const JointIndex axle = AddHinge(&builder, "axle", wheel, Vec3::Zero());
  builder.AddForceElement(std::make_unique<JointSpringDamper>("spring", axle, k, 0.0,
                                                              Eigen::VectorXd::Constant(1, rest)));
  const Model model = std::move(builder).Build();
  const JointSpace space(model);
  State s(model);
  space.SetState(Eigen::VectorXd::Constant(1, 2.5), Eigen::VectorXd::Constant(1, 1.0), &s);
  RattleOptions options;
  options.track_energy = true;
  Rattle rattle(model, options);
  const double h = 1e-3;
  Eigen::VectorXd q, f(model.num_coordinates()), tau(1);
  Eigen::VectorXd q_prev;
  space.GetPositions(s, &q_prev);
  double tau_prev = -k * (q_prev(0) - rest);
  double q_max = q_prev(0), largest_torque_error = 0.0;
  for (int n = 0; n < 10000; ++n) {
    rattle.Step(&s, h);
    space.GetPositions(s, &q);
    // The element's torque, from its generalized force: f = Vᵀ τ, and AddEffort with τ = 1 gives
    // Vᵀ, so τ = ⟨f, Vᵀ⟩ / |Vᵀ|².
    f.setZero();
    model.force_elements()[0]->AddGeneralizedForce(model, s, f);
    Eigen::VectorXd unit = Eigen::VectorXd::Zero(model.num_coordinates());
    space.AddEffort(s, Eigen::VectorXd::Ones(1), unit);
    const double torque = f.dot(unit) / unit.squaredNorm();
    largest_torque_error = std::max(largest_torque_error, std::abs(torque + k * (q(0) - rest)));
    // |Δτ| = k |Δq| ≤ k |v|max h, with |v|max ≤ √(v0² + k (q0 − rest)²/I) ≈ 1.12 rad/s.
    ASSERT_LT(std::abs(torque - tau_prev), k * 1.2 * h) << "step " << n << " at q = " << q(0);
    tau_prev = torque;
    q_max = std::max(q_max, q(0));
  }
  std::printf(
      "  spring: largest q = %.6f (π = %.6f), torque vs −k(q − q0): %.3g, energy error %.3g\n",
      q_max, kTwoPi / 2, largest_torque_error, rattle.stats().max_energy_error);
  EXPECT_GT(q_max, kTwoPi / 2 + 0.5);
  EXPECT_LT(largest_torque_error, 1e-12);
  // Energy ½ I v² + ½ k (q − q₀)² = 1.125 J; RATTLE's error is O(h²) and bounded.
  EXPECT_LT(rattle.stats().max_energy_error, 1e-5);
}

// A gear of ratio 1.5 between two wheels (coupling joint) through 5 turns of its leader.
TEST(ContinuousAngles, AGearOfRatioOneAndAHalfHoldsThroughFiveTurns) {
  ModelBuilder builder;
  const BodyIndex motor = builder.AddBody(Wheel("motor"));
  const BodyIndex wheel = builder.AddBody(Wheel("wheel", 0.7));
  const JointIndex leader = AddHinge(&builder, "motor_axle", motor, Vec3::Zero());
  const JointIndex follower = AddHinge(&builder, "wheel_axle", wheel, Vec3(1, 0, 0));
  JointSpec gear;
  gear.name = "gear";
  gear.type = "coupling";
  gear.attributes = {{"leader", "motor_axle"}, {"follower", "wheel_axle"}, {"ratio", "1.5"}};
  builder.AddJoint(Registry().Create(gear, builder));
  const Model model = std::move(builder).Build();
  const JointSpace space(model);
  const int ql = space.position_offset(leader), qf = space.position_offset(follower);
  State s(model);
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(2), v0(2);
  v0(ql) = kTwoPi;
  v0(qf) = 1.5 * kTwoPi;
  space.SetState(q0, v0, &s);
  Rattle rattle(model);
  Eigen::VectorXd q;
  double worst = 0.0;
  for (int n = 0; n < 5000; ++n) {
    rattle.Step(&s, 1e-3);
    space.GetPositions(s, &q);
    worst = std::max(worst, std::abs(q(qf) - 1.5 * q(ql)));
  }
  std::printf("  gear 1.5: leader %.6f rad (%.3f turns), max |q_f − 1.5 q_l| = %.3g\n", q(ql),
              q(ql) / kTwoPi, worst);
  EXPECT_GT(q(ql), 5 * kTwoPi - 0.01);
  EXPECT_LE(worst, 1e-12);
}

}  // namespace
}  // namespace orthodyn
