#include "orthodyn/solvers/generalized_alpha.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "orthodyn/core/error.h"
#include "orthodyn/core/invariants.h"
#include "orthodyn/core/joint_force_elements.h"
#include "orthodyn/core/joint_space.h"
#include "orthodyn/core/model.h"
#include "orthodyn/core/state.h"
#include "orthodyn/io/urdf_coordinates.h"
#include "orthodyn/io/urdf_loader.h"
#include "orthodyn/joints/registry.h"
#include "orthodyn/solvers/joint_inputs.h"
#include "orthodyn/solvers/kkt_structure.h"
#include "orthodyn/solvers/rattle.h"
#include "orthodyn/solvers/tangent_kkt_solver.h"
#include "testing/constraint_residuals.h"
#include "testing/revolute_chain.h"
#include "testing/scenes.h"
#include "testing/shared_robots.h"
#include "testing/spring_chain.h"

namespace orthodyn {
namespace {

using ::testing::HasSubstr;

constexpr double kEpsilon = std::numeric_limits<double>::epsilon();

// A spatial pendulum of n links of 0.5 m and 1 kg hanging from the world by revolute joints whose
// axes alternate between x and y, so that every link swings out of the plane of the one above it.
Model SpatialPendulum(int n) { return testing::RevoluteChain(n, 0.5, 1.0, 2e-3); }

State SwingingPendulum(const Model& model) {
  const JointSpace space(model);
  State s(model);
  Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(space.num_positions(), 0.8, -0.5);
  Eigen::VectorXd v = Eigen::VectorXd::LinSpaced(space.num_velocities(), 0.0, 1.0);
  space.SetState(q, v, &s);
  return s;
}

struct EndPoint {
  Eigen::VectorXd x, xdot;
};

EndPoint RunTo(Integrator* integrator, State s, double t_end, double h) {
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
  const EndPoint reference = RunTo(&rattle, start, t_end, steps.back() / 64);
  std::vector<double> x_errors, xdot_errors;
  for (double h : steps) {
    GeneralizedAlpha integrator(model);
    const EndPoint run = RunTo(&integrator, start, t_end, h);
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

// The stiff chain of compliant_rows_test.cc (testing/spring_chain.h).
constexpr int kChainBodies = testing::kSpringChainBodies;

Model CompliantSpringChain(double k, double d, double m) { return testing::SpringChain(k, d, m); }

State StretchedAtRest(const Model& model) { return testing::StretchedSpringChain(model); }

// Kinetic energy plus every element's potential (gravity's and the springs', also of a
// spring-damper): the energy that the dampers can only take away.
double MechanicalEnergy(const Model& model, const State& state) {
  double E = KineticEnergy(model, state);
  for (const auto& element : model.force_elements()) E += element->PotentialEnergy(model, state);
  return E;
}

// The chain is linear with proportional damping, so it splits into modes m q̈ + d_i q̇ + k_i q = 0
// (gravity only shifts the rest point), each started at rest. On such a mode the step map's
// eigenvalues lie in the closed unit disc for all h² k/m, h d/m and ρ∞, and from rest with the
// start of generalized_alpha.h (ẍ_0 from the step's own matrix) the energy of the mode never rises
// above its initial value (checked on a grid of h² k/m from 1e-10 to 1e7, h d/m from 0 to 1e5, ρ∞
// from 0 to 1: the largest rise was 4e-14 relative, round-off). So E stays at or below E₀ up to
// the round-off of evaluating it: a sum of terms of size |E₀| and the springs' ½ k q², each
// rounded, over 10⁴ steps, a relative 1e-10 is a thousandfold margin on 1e4 · ε.
void ExpectNoEnergyGain(const Model& model, const std::string& what) {
  State state = StretchedAtRest(model);
  const double E0 = MechanicalEnergy(model, state);
  double scale = std::abs(E0);
  for (const auto& element : model.force_elements()) {
    scale += std::abs(element->PotentialEnergy(model, state));
  }
  GeneralizedAlpha integrator(model);
  double largest = E0;
  for (int n = 0; n < 10000; ++n) {
    integrator.Step(&state, 1e-3);
    ASSERT_TRUE(state.x.allFinite() && state.xdot.allFinite()) << what << " at step " << n;
    largest = std::max(largest, MechanicalEnergy(model, state));
  }
  const IntegratorStats& stats = integrator.stats();
  std::printf(
      "%s: E₀ = %.6g, max E − E₀ = %.3g (%.3g of the scale), E_end − E₀ = %.3g, max |Φ| = "
      "%.3g; Newton iterations per step %.2f, factorizations per step %.2f\n",
      what.c_str(), E0, largest - E0, (largest - E0) / scale, MechanicalEnergy(model, state) - E0,
      stats.max_position_residual,
      static_cast<double>(stats.newton_iterations) / static_cast<double>(stats.steps),
      static_cast<double>(stats.numeric_factorizations) / static_cast<double>(stats.steps));
  EXPECT_NEAR(state.t, 10.0, 1e-9);
  EXPECT_EQ(stats.rejected_steps, 0) << what;
  EXPECT_LE(stats.max_position_residual, 1e-10) << what;
  EXPECT_LE(largest - E0, 1e-10 * scale) << what << ": E₀ = " << E0;
}

class GeneralizedAlphaStiffChain : public ::testing::TestWithParam<double> {};

TEST_P(GeneralizedAlphaStiffChain, CompliantSpringsAreStableAtOneMillisecond) {
  const double k = GetParam();
  ExpectNoEnergyGain(CompliantSpringChain(k, 0.0, 1.0),
                     ("springs, k = " + std::to_string(k)).c_str());
}

TEST_P(GeneralizedAlphaStiffChain, CompliantDampersOnOneGramBodiesAreStable) {
  // h d / m = 1e4.
  const double k = GetParam();
  ExpectNoEnergyGain(CompliantSpringChain(k, 1e4, 1e-3),
                     "spring-dampers, k = " + std::to_string(k));
}

INSTANTIATE_TEST_SUITE_P(Stiffness, GeneralizedAlphaStiffChain,
                         ::testing::Values(1e2, 1e4, 1e6, 1e8, 1e9));

void ExpectConstraintsHold(const Model& model, State s, double h, int steps, const char* what) {
  GeneralizedAlpha integrator(model);
  testing::ExpectConstraintsHoldEveryStep(integrator, model, s, h, steps, what);
}

TEST(GeneralizedAlpha, ConstraintsHoldAfterEveryStepOfASpinningTop) {
  const Model model = testing::HeavyTop();
  ExpectConstraintsHold(model, testing::SpinningTop(model), 1e-3, 2000, "heavy top");
}

TEST(GeneralizedAlpha, ConstraintsHoldAfterEveryStepOfASpatialPendulum) {
  const Model model = SpatialPendulum(3);
  ExpectConstraintsHold(model, SwingingPendulum(model), 1e-3, 2000, "3-link pendulum");
}

// A step the iteration cannot converge on (the top turns 10 rad in it, and the iteration may
// take only 3 steps), with no halving allowed: Step throws with the time and the element, and
// leaves the state exactly as it was.
TEST(GeneralizedAlpha, AFailedStepThrowsWithTheTimeAndTheElementAndLeavesTheState) {
  const Model model = testing::HeavyTop();
  State s = testing::SpinningTop(model);
  GeneralizedAlphaOptions options;
  options.max_newton_iterations = 3;
  GeneralizedAlpha integrator(model, options);
  IntegratorOptions policy;
  policy.max_step_halvings = 0;
  integrator.set_options(policy);
  s.t = 0.25;
  const State before = s;
  try {
    integrator.Step(&s, 0.5);
    FAIL() << "expected a NumericalError";
  } catch (const NumericalError& e) {
    std::printf("%s\n", e.what());
    EXPECT_THAT(e.what(), HasSubstr("t = 0.25: generalized-α: "));
    EXPECT_FALSE(e.element().empty());
    EXPECT_THAT(e.what(), HasSubstr(e.element()));
    EXPECT_THAT(e.element(), HasSubstr("top"));
    EXPECT_DOUBLE_EQ(e.time(), 0.25);
    EXPECT_GE(e.iterations(), 1);
  }
  EXPECT_EQ(s.t, before.t);
  EXPECT_EQ(s.x, before.x);
  EXPECT_EQ(s.xdot, before.xdot);
  EXPECT_EQ(s.reference_positions, before.reference_positions);
  EXPECT_EQ(integrator.stats().rejected_steps, 1);
  EXPECT_EQ(integrator.stats().rejected_newton, 1);
  // With the default iteration limit and halving, the same step goes through in smaller ones.
  GeneralizedAlpha patient(model);
  patient.Step(&s, 0.5);
  EXPECT_DOUBLE_EQ(s.t, 0.75);
  EXPECT_TRUE(s.x.allFinite() && s.xdot.allFinite());
  EXPECT_GE(patient.stats().rejected_steps, 1);
  std::printf("the step of 0.5 s in halves: %lld steps, %lld rejected\n",
              static_cast<long long>(patient.stats().steps),
              static_cast<long long>(patient.stats().rejected_steps));
}

// Newton's changes of x in one step of the spinning heavy top at h = 0.02 (it turns 0.4 rad per
// step), with and without the constraint Hessians.
std::vector<double> NewtonChanges(NewtonHessian newton_hessian) {
  const Model model = testing::HeavyTop();
  State s = testing::SpinningTop(model);
  GeneralizedAlphaOptions options;
  options.newton_hessian = newton_hessian;
  options.max_newton_iterations = 60;
  std::vector<double> changes;
  options.newton_observer = [&](int, double, double change) { changes.push_back(change); };
  GeneralizedAlpha integrator(model, options);
  integrator.Step(&s, 0.02);
  changes.clear();  // the second step, which starts from the history
  integrator.Step(&s, 0.02);
  for (double c : changes)
    std::printf("%s %.3e\n", newton_hessian == NewtonHessian::kAlways ? "newton" : "fixed", c);
  return changes;
}

// The order of convergence from three successive changes c of the iterates, log(c₃/c₂) /
// log(c₂/c₁), over the first three that stand above 1000 round-off floors of x (ε, |x| ≤ 1 here).
double ConvergenceOrder(const std::vector<double>& changes) {
  std::vector<double> clear;
  for (double c : changes) {
    if (c > 1e3 * kEpsilon) clear.push_back(c);
  }
  EXPECT_GE(clear.size(), 3u);
  if (clear.size() < 3) return 0.0;
  return std::log(clear[2] / clear[1]) / std::log(clear[1] / clear[0]);
}

// The top's reactions (its orthonormality stresses at 20 rad/s, the pivot's force) make the
// iteration without Hessians contract only linearly, at about β' |∇²Φ λ| / m, here 0.04; with
// them the iteration is Newton's, of order 2.
TEST(GeneralizedAlpha, NewtonWithTheConstraintHessiansConvergesQuadratically) {
  const double newton = ConvergenceOrder(NewtonChanges(NewtonHessian::kAlways));
  const double fixed = ConvergenceOrder(NewtonChanges(NewtonHessian::kNever));
  std::printf("order of convergence: %.2f with the Hessians, %.2f without\n", newton, fixed);
  EXPECT_GT(newton, 1.8);
  EXPECT_LT(fixed, 1.3);
}

// A sliver of a step (landing on an output time) solves Φ / β' with β' ~ 1e-28: its ẍ carries the
// positions' round-off over h², and a history rescaled from it by h / a_h sent the next full step
// off (Newton diverged at every halving). The next step starts afresh instead, a local O(h³)
// change that stays well below the method's own O(h²) global error.
TEST(GeneralizedAlpha, AStepAfterASliverOfAStepStartsAfresh) {
  const Model model = SpatialPendulum(3);
  const State start = SwingingPendulum(model);
  const double h = 1e-3;
  auto run = [&](double sliver) {
    GeneralizedAlpha integrator(model);
    State s = start;
    for (int n = 0; n < 10; ++n) integrator.Step(&s, h);
    if (sliver > 0.0) integrator.Step(&s, sliver);
    for (int n = 0; n < 100; ++n) integrator.Step(&s, h);
    return s;
  };
  const State plain = run(0.0);
  Rattle rattle(model);
  const EndPoint reference = RunTo(&rattle, start, plain.t, h / 64);
  const double own_error = (plain.x - reference.x).cwiseAbs().maxCoeff();
  for (double sliver : {1e-10, 1e-14}) {
    const State after = run(sliver);
    EXPECT_LE((after.x - plain.x).cwiseAbs().maxCoeff(), 0.1 * own_error) << "sliver " << sliver;
  }
}

// t = 125 · 0.04 arrives with round-off above t's own (4e-14 short of 5): fixed-step Advance()
// takes that last step whole instead of leaving a sliver of one, so 5 s take 125 steps and the
// run goes on at full steps (generalized-α diverged after such a sliver before it started afresh).
TEST(Integrators, FixedStepAdvanceLeavesNoSliverOfAStep) {
  const Model model = SpatialPendulum(2);
  for (const std::string& name : IntegratorNames()) {
    State s = SwingingPendulum(model);
    const std::unique_ptr<Integrator> integrator = MakeIntegrator(name, model);
    integrator->Advance(&s, 5.0, 0.04);
    EXPECT_EQ(integrator->stats().steps, 125) << name;
    EXPECT_EQ(s.t, 5.0) << name;
    integrator->Advance(&s, 10.0, 0.04);
    EXPECT_EQ(integrator->stats().steps, 250) << name;
  }
}

// The stored a_n approximates ẍ(t_n + (α_m − α_f) h), so a step of another size must rescale its
// offset from ẍ_n (generalized_alpha.h); without that every change of h costs an O(h) error in a
// and the method falls to first order (measured: order 0.95 at ρ∞ = 0.2, where α_m − α_f = −0.5).
// Steps that cycle through h, h/2, h/2 converge at order 2, in x and ẋ.
TEST(GeneralizedAlpha, ChangingStepsConvergeAtOrderTwo) {
  const Model model = SpatialPendulum(2);
  const State start = SwingingPendulum(model);
  Rattle rattle(model);
  const EndPoint reference = RunTo(&rattle, start, 1.0, 5e-4 / 64);
  GeneralizedAlphaOptions options;
  options.rho_infinity = 0.2;
  double last_x = 0.0, last_xdot = 0.0;
  for (double h : {4e-3, 2e-3, 1e-3, 5e-4}) {
    GeneralizedAlpha integrator(model, options);
    State s = start;
    for (long cycle = 0; cycle < std::lround(0.5 / h); ++cycle) {
      integrator.Step(&s, h);
      integrator.Step(&s, 0.5 * h);
      integrator.Step(&s, 0.5 * h);
    }
    ASSERT_NEAR(s.t, 1.0, 1e-9);
    const double e_x = (s.x - reference.x).cwiseAbs().maxCoeff();
    const double e_xdot = (s.xdot - reference.xdot).cwiseAbs().maxCoeff();
    if (last_x > 0.0) {
      std::printf("h = %g: order %.3f in x, %.3f in ẋ\n", h, std::log2(last_x / e_x),
                  std::log2(last_xdot / e_xdot));
      EXPECT_NEAR(std::log2(last_x / e_x), 2.0, 0.15) << "x, h = " << h;
      EXPECT_NEAR(std::log2(last_xdot / e_xdot), 2.0, 0.15) << "ẋ, h = " << h;
    }
    last_x = e_x;
    last_xdot = e_xdot;
  }
}

// A thin rod (a zero principal moment, so the solver takes the augmented path, which has no
// compliant rows) on a hinge with a torsion spring: the spring, on the compliant path by default,
// must then act as an explicit force. Without gravity the motion is q(t) = q₀ cos(ω t),
// ω² = k / (m L² / 3); the error at t = 1 s falls at order 2.
TEST(Integrators, CompliantElementsAreForcesOnTheAugmentedPath) {
  ModelBuilder builder;
  const double m = 0.7, L = 1.3, k = 5.0, q0 = 0.5;
  const BodyIndex rod = builder.AddBody(
      Body("rod", m, Vec3(L / 2, 0, 0), Vec3(0.0, m * L * L / 12, m * L * L / 12).asDiagonal()));
  JointSpec spec;
  spec.name = "hinge";
  spec.type = "revolute";
  spec.bodies = {kWorld, rod};
  const JointIndex hinge = builder.AddJoint(JointRegistry::WithBuiltins().Create(spec));
  builder.AddForceElement(
      std::make_unique<JointSpringDamper>("spring", hinge, k, 0.0, Eigen::VectorXd::Zero(1)));
  const Model model = std::move(builder).Build();
  ASSERT_EQ(model.num_compliant_groups(), 1);
  const JointSpace space(model);
  State start(model);
  space.SetState(Eigen::VectorXd::Constant(1, q0), Eigen::VectorXd::Zero(1), &start);
  const double omega = std::sqrt(k / (m * L * L / 3));
  // Both integrators: each must apply the spring as a force where the solver has no rows for it.
  auto check = [&](auto make, const char* name) {
    std::vector<double> errors;
    for (double h : {2e-3, 1e-3, 5e-4}) {
      auto integrator = make();
      ASSERT_THAT(integrator->workspace().solver_method(), HasSubstr("augmented")) << name;
      State s = start;
      integrator->Advance(&s, 1.0, h);
      Eigen::VectorXd q;
      space.GetPositions(s, &q);
      errors.push_back(std::abs(q(0) - q0 * std::cos(omega * s.t)));
    }
    for (size_t i = 1; i < errors.size(); ++i) {
      EXPECT_NEAR(std::log2(errors[i - 1] / errors[i]), 2.0, 0.15) << name << ", pair " << i;
    }
    EXPECT_LT(errors.back(), 1e-3 * q0) << name;  // and the spring acted: q went through −0.46
  };
  check([&] { return std::make_unique<GeneralizedAlpha>(model); }, "generalized-α");
  check([&] { return std::make_unique<Rattle>(model); }, "RATTLE");
}

// Real robots from a pose, falling under gravity for 1 s: the UR5 (no joint dampers) and the
// Panda (URDF damping, so compliant rows). At 1 ms and 0.5 ms against RATTLE at 1/32 ms the error
// falls at order 2; the cost per step is printed.
class GeneralizedAlphaRobot : public ::testing::TestWithParam<const char*> {};

TEST_P(GeneralizedAlphaRobot, ConvergesAtOrderTwoFromAPose) {
  ORTHODYN_REQUIRE_SHARED_ROBOTS();
  const JointRegistry registry = JointRegistry::WithBuiltins();
  const UrdfModel robot = LoadUrdfFile(testing::kSharedRobots / GetParam(), registry);
  const Model& model = robot.model;
  const JointSpace space(model);
  const UrdfJointMap map(robot, space);  // mimic followers placed from their leaders
  const auto n = static_cast<Eigen::Index>(robot.joint_names.size());
  State start(model);
  space.SetState(map.ToSpacePositions(Eigen::VectorXd::LinSpaced(n, -0.6, 0.9)),
                 map.ToSpaceVelocities(Eigen::VectorXd::LinSpaced(n, 0.5, -0.5)), &start);
  const double t_end = 1.0;
  Rattle rattle(model);
  const EndPoint reference = RunTo(&rattle, start, t_end, 1e-3 / 32);
  std::vector<double> errors;
  for (double h : {2e-3, 1e-3, 5e-4}) {
    GeneralizedAlpha integrator(model);
    const EndPoint run = RunTo(&integrator, start, t_end, h);
    errors.push_back((run.x - reference.x).cwiseAbs().maxCoeff());
    const IntegratorStats& stats = integrator.stats();
    std::printf(
        "%s (%d bodies, %d compliant rows), h = %g: |e_x| = %.3e, Newton iterations per "
        "step %.2f, factorizations per step %.2f, rejected %lld\n",
        GetParam(), model.num_bodies(), model.num_compliant_rows(), h, errors.back(),
        static_cast<double>(stats.newton_iterations) / static_cast<double>(stats.steps),
        static_cast<double>(stats.numeric_factorizations) / static_cast<double>(stats.steps),
        static_cast<long long>(stats.rejected_steps));
  }
  for (size_t i = 1; i < errors.size(); ++i) {
    const double order = std::log2(errors[i - 1] / errors[i]);
    std::printf("%s: order %.3f\n", GetParam(), order);
    EXPECT_NEAR(order, 2.0, 0.15) << GetParam() << ", pair " << i;
  }
}

INSTANTIATE_TEST_SUITE_P(SharedRobots, GeneralizedAlphaRobot,
                         ::testing::Values("ur5_robot.urdf", "panda.urdf"));

TEST(GeneralizedAlpha, IsMadeByName) {
  const Model model = testing::HeavyTop();
  EXPECT_THAT(IntegratorNames(), ::testing::Contains("generalized-alpha"));
  const std::unique_ptr<Integrator> integrator = MakeIntegrator("generalized-alpha", model);
  EXPECT_EQ(integrator->name(), "generalized-alpha");
  EXPECT_STREQ(integrator->label(), "generalized-α");
  EXPECT_EQ(integrator->order(), 2);
  State s = testing::SpinningTop(model);
  integrator->Advance(&s, 0.01, 1e-3);
  EXPECT_EQ(integrator->stats().steps, 10);
}

TEST(GeneralizedAlpha, RejectsOptionsOutsideTheirRange) {
  const Model model = testing::HeavyTop();
  GeneralizedAlphaOptions options;
  options.rho_infinity = 1.5;
  EXPECT_THAT([&] { GeneralizedAlpha integrator(model, options); },
              ::testing::ThrowsMessage<std::invalid_argument>(
                  HasSubstr("rho_infinity must be in [0, 1], got 1.5")));
  options = {};
  options.max_newton_iterations = 0;
  EXPECT_THROW(GeneralizedAlpha(model, options), std::invalid_argument);
  options = {};
  options.newton_tolerance = 0.0;
  EXPECT_THROW(GeneralizedAlpha(model, options), std::invalid_argument);
}

// A run after Restart() does not depend on the run before it: its first step starts again from
// forward dynamics, exactly as a fresh integrator's does, even from the state the last run ended
// in (whose stored accelerations would otherwise continue that run).
TEST(GeneralizedAlpha, RestartStartsANewRun) {
  const Model model = SpatialPendulum(3);
  State a = SwingingPendulum(model);
  GeneralizedAlpha reused(model), fresh(model);
  for (int n = 0; n < 5; ++n) reused.Step(&a, 1e-3);
  State b = a;
  reused.Restart();
  EXPECT_EQ(reused.stats().steps, 0);
  for (int n = 0; n < 3; ++n) {
    reused.Step(&a, 1e-3);
    fresh.Step(&b, 1e-3);
  }
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.xdot, b.xdot);
  EXPECT_EQ(reused.stats().numeric_factorizations, fresh.stats().numeric_factorizations);
  EXPECT_EQ(reused.stats().newton_iterations, fresh.stats().newton_iterations);
}

// Energy is tracked when asked: the largest |E − E₀| over the steps, E₀ at the run's start.
TEST(GeneralizedAlpha, TracksTheEnergyError) {
  const Model model = testing::HeavyTop();
  State s = testing::SpinningTop(model);
  const double E0 = *TotalEnergy(model, s);
  GeneralizedAlphaOptions options;
  options.track_energy = true;
  GeneralizedAlpha integrator(model, options);
  double largest = 0.0;
  for (int n = 0; n < 1000; ++n) {
    integrator.Step(&s, 1e-3);
    largest = std::max(largest, std::abs(*TotalEnergy(model, s) - E0));
  }
  const IntegratorStats& stats = integrator.stats();
  ASSERT_TRUE(stats.energy_defined);
  EXPECT_EQ(stats.initial_energy, E0);
  EXPECT_EQ(stats.max_energy_error, largest);
  std::printf("heavy top, 1 s at 1 ms: max |E − E₀| = %.3g of E₀ = %.6g\n", largest, E0);
}

}  // namespace
}  // namespace orthodyn
