#include "orthodyn/solvers/dopri5.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <memory>
#include <vector>

#include "orthodyn/core/error.h"
#include "orthodyn/core/force_element.h"
#include "orthodyn/core/joint_force_elements.h"
#include "orthodyn/core/joint_space.h"
#include "orthodyn/core/model.h"
#include "orthodyn/core/state.h"
#include "orthodyn/joints/registry.h"
#include "orthodyn/solvers/joint_inputs.h"
#include "orthodyn/solvers/kkt_structure.h"
#include "orthodyn/solvers/tangent_kkt_solver.h"
#include "testing/constraint_residuals.h"
#include "testing/revolute_chain.h"
#include "testing/scenes.h"

// Its own namespace: solvers_test is a unity build, and the helpers' names are the other tests'.
namespace orthodyn::dopri5_test {
namespace {

using ::testing::HasSubstr;

constexpr double kEpsilon = std::numeric_limits<double>::epsilon();

// A spatial double pendulum of 1 m, 1 kg links (axes x then y), released from 1.0 and 0.6 rad
// with the lower link turning: smooth, non-stiff, of unit size.
Model DoublePendulum() { return testing::RevoluteChain(2, 1.0, 1.0, 1e-2); }

State Released(const Model& model) {
  const JointSpace space(model);
  State s(model);
  Eigen::VectorXd q(2), v(2);
  q << 1.0, 0.6;
  v << 0.0, 1.0;
  space.SetState(q, v, &s);
  return s;
}

State RunFixed(const Model& model, State s, double t_end, double h) {
  Dopri5 integrator(model);
  const long steps = std::lround(t_end / h);
  for (long n = 0; n < steps; ++n) integrator.Step(&s, h);
  EXPECT_NEAR(s.t, t_end, 1e-9);
  return s;
}

double MaxDifference(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

// Fifth order: the error at t = 2 falls as h⁵. The reference at h = 2.5e-4, 10 times below the
// smallest step, is 1e5 times closer than that step's run; its round-off, measured against a
// rerun at half its step, is 5e-14 after 8000 steps, a sixth of the smallest error measured
// (3e-13), so the measured slope is the method's to about 0.1. A least-squares slope over a
// factor of 8 in h; the pairs are printed.
TEST(Dopri5, ConvergesAtOrderFiveAtFixedSteps) {
  const Model model = DoublePendulum();
  const State start = Released(model);
  const double t_end = 2.0;
  const State reference = RunFixed(model, start, t_end, 2.5e-4);
  const std::vector<double> steps = {0.02, 0.01, 0.005, 0.0025};
  std::vector<double> log_h, log_e;
  for (double h : steps) {
    const State run = RunFixed(model, start, t_end, h);
    const double error = MaxDifference(run.x, reference.x);
    std::printf("h = %g: max |x - x_ref| = %.3e, max |xdot - xdot_ref| = %.3e\n", h, error,
                MaxDifference(run.xdot, reference.xdot));
    log_h.push_back(std::log(h));
    log_e.push_back(std::log(error));
  }
  const double n = static_cast<double>(steps.size());
  double sh = 0, se = 0, shh = 0, she = 0;
  for (size_t i = 0; i < steps.size(); ++i) {
    sh += log_h[i];
    se += log_e[i];
    shh += log_h[i] * log_h[i];
    she += log_h[i] * log_e[i];
  }
  const double slope = (n * she - sh * se) / (n * shh - sh * sh);
  std::printf("measured order (least squares over h = 0.02 .. 0.0025): %.3f\n", slope);
  EXPECT_GE(slope, 4.5);
  for (size_t i = 1; i < steps.size(); ++i) {
    std::printf("h = %g -> %g: order %.3f\n", steps[i - 1], steps[i],
                (log_e[i - 1] - log_e[i]) / (log_h[i - 1] - log_h[i]));
  }
}

// The drift without projection after a step at h = 0.01 would be the local error, about 1e-9
// here; with it the residuals stay at round-off (testing::ExpectConstraintsHoldEveryStep).
void ExpectConstraintsHold(const Model& model, State s, double h, int steps, const char* what) {
  Dopri5 integrator(model);
  const State end = testing::ExpectConstraintsHoldEveryStep(integrator, model, s, h, steps, what);
  EXPECT_LE(integrator.stats().max_velocity_residual,
            1e-12 * std::max(1.0, end.xdot.cwiseAbs().maxCoeff()));
}

TEST(Dopri5, ConstraintsHoldAfterEveryStepOfADoublePendulum) {
  const Model model = DoublePendulum();
  ExpectConstraintsHold(model, Released(model), 1e-2, 500, "double pendulum");
}

TEST(Dopri5, ConstraintsHoldAfterEveryStepOfASpinningTop) {
  const Model model = testing::HeavyTop();
  ExpectConstraintsHold(model, testing::SpinningTop(model), 2e-3, 1000, "heavy top");
}

// The double pendulum with a torsion spring (20 N m/rad, no damper) in its upper joint, on the
// compliant path (ForcePath::kCompliant) that RATTLE and generalized-α solve for as rows.
Model SprungDoublePendulum() {
  ModelBuilder builder;
  const JointRegistry registry = JointRegistry::WithBuiltins();
  BodyIndex parent = kWorld;
  JointIndex first;
  for (int i = 0; i < 2; ++i) {
    const BodyIndex link = builder.AddBody(Body("link" + std::to_string(i), 1.0, Vec3(0, 0, -0.5),
                                                Vec3(1.0 / 12, 1.0 / 12, 1e-2).asDiagonal()));
    JointSpec spec;
    spec.name = "j" + std::to_string(i);
    spec.type = "revolute";
    spec.bodies = {parent, link};
    if (parent != kWorld) spec.X_PJ.col(3) = Vec3(0, 0, -1.0);
    spec.axis = i == 0 ? Vec3::UnitX() : Vec3::UnitY();
    const JointIndex j = builder.AddJoint(registry.Create(spec));
    if (i == 0) first = j;
    parent = link;
  }
  builder.AddForceElement(
      std::make_unique<JointSpringDamper>("spring", first, 20.0, 0.0, Eigen::VectorXd::Zero(1)));
  builder.SetGravity(Vec3(0, 0, -9.81));
  return std::move(builder).Build();
}

// Dopri5 evaluates compliant elements as explicit forces (its Workspace has no compliant rows):
// the spring's potential, ~10 J over the swing, is then part of a conserved energy, which a
// fifth-order step keeps to |∇E| (~30 N) times the position error; at h = 5e-3 that is ~1e-11
// without the spring (above), and the spring, doubling the top joint's frequency, multiplies it
// by at most 2⁵: 1e-8 bounds 30 × 3e-10, and a spring left out would miss by joules.
TEST(Dopri5, CompliantElementsAreExplicitForces) {
  const Model model = SprungDoublePendulum();
  ASSERT_GT(model.num_compliant_groups(), 0);
  Dopri5Options options;
  options.track_energy = true;
  Dopri5 integrator(model, options);
  State s = Released(model);
  for (int n = 0; n < 400; ++n) integrator.Step(&s, 5e-3);
  std::printf("sprung double pendulum, 2 s at 5 ms: max |E - E0| = %.3g J\n",
              integrator.stats().max_energy_error);
  EXPECT_TRUE(integrator.stats().energy_defined);
  EXPECT_LE(integrator.stats().max_energy_error, 1e-8);
  EXPECT_LE(integrator.stats().max_position_residual, 1e-12);
}

struct ControlledRun {
  State state;
  IntegratorStats stats;
  double cpu_s;
};

ControlledRun Controlled(const Model& model, State s, double t_end, double tolerance) {
  Dopri5 integrator(model);
  IntegratorOptions policy;
  policy.rtol = tolerance;
  policy.atol = tolerance;
  integrator.set_options(policy);
  const auto start = std::chrono::steady_clock::now();
  integrator.Advance(&s, t_end, 1e-3);
  const double cpu =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return {s, integrator.stats(), cpu};
}

// Each step's local error stays within the tolerance; over a few seconds of a non-chaotic stretch
// the global error is then a modest multiple of it, and (the controller making the local error
// ~ tol) falls with it: at order 5, with error per unit step ~ tol^(4/5) at worst (the local error
// per step over h ~ tol^(1/5)), a factor 100 in tol gains at least 100^(4/5) = 40, so ≥ 10 is a
// margin of 4. The reference is a fixed-step run at h = 5e-4, error ~ 1e-14. The final point
// falls inside a step: it is the continuous extension, projected.
TEST(Dopri5, ErrorControlFollowsTheTolerance) {
  const Model model = DoublePendulum();
  const State start = Released(model);
  const double t_end = 3.0;
  const State reference = RunFixed(model, start, t_end, 5e-4);
  const std::vector<double> tolerances = {1e-6, 1e-8, 1e-10};
  std::vector<double> errors;
  for (double tol : tolerances) {
    const ControlledRun run = Controlled(model, start, t_end, tol);
    EXPECT_EQ(run.state.t, t_end);
    const double error = MaxDifference(run.state.x, reference.x);
    errors.push_back(error);
    std::printf(
        "tol %g: %lld steps, %lld rejected, h from %.3g to %.3g, %.3g s CPU; max |x - x_ref| = "
        "%.3e (%.3g tol), max |xdot - xdot_ref| = %.3e; max |Phi| %.3g\n",
        tol, static_cast<long long>(run.stats.steps),
        static_cast<long long>(run.stats.rejected_steps), run.stats.min_step, run.stats.max_step,
        run.cpu_s, error, error / tol, MaxDifference(run.state.xdot, reference.xdot),
        run.stats.max_position_residual);
    EXPECT_LT(error, 100.0 * tol) << "tol " << tol;
    EXPECT_EQ(run.stats.rejected_steps, run.stats.rejected_error) << "tol " << tol;
    EXPECT_LE(run.stats.max_position_residual, 1e-12);
    const testing::ConstraintResidualsAt r = testing::ConstraintResiduals(model, run.state);
    EXPECT_LE(r.position, 1e-12);
    EXPECT_LE(r.velocity, 1e-12 * std::max(1.0, run.state.xdot.cwiseAbs().maxCoeff()));
  }
  for (size_t i = 1; i < errors.size(); ++i) {
    EXPECT_GE(errors[i - 1] / errors[i], 10.0) << "tol " << tolerances[i];
  }
}

// Dense output: Advance() to a sequence of output times takes the steps a single Advance() to the
// last one takes (it does not shorten them to land on each), so its final point is that run's,
// bit for bit, and every intermediate point, interpolated and projected, is as close to the
// reference as the steps themselves (within 100 tol, as above) with the constraints at round-off.
TEST(Dopri5, AdvanceToManyOutputTimesTakesTheStepsOfOne) {
  const Model model = DoublePendulum();
  const State start = Released(model);
  const double tol = 1e-8;
  const ControlledRun single = Controlled(model, start, 2.0, tol);
  Dopri5 integrator(model);
  IntegratorOptions policy;
  policy.rtol = tol;
  policy.atol = tol;
  integrator.set_options(policy);
  State s = start;
  double worst_error = 0.0;
  for (int n = 1; n <= 200; ++n) {
    const double t = 0.01 * n;
    integrator.Advance(&s, t, 1e-3);
    ASSERT_EQ(s.t, t);
    if (n % 20 == 7) {
      const State reference = RunFixed(model, start, t, 5e-4);
      worst_error = std::max(worst_error, MaxDifference(s.x, reference.x));
      const testing::ConstraintResidualsAt r = testing::ConstraintResiduals(model, s);
      EXPECT_LE(r.position, 1e-12) << "t = " << t;
      EXPECT_LE(r.velocity, 1e-12 * std::max(1.0, s.xdot.cwiseAbs().maxCoeff())) << "t = " << t;
    }
  }
  std::printf("200 outputs over 2 s: %lld steps (one Advance: %lld); worst error at outputs %.3e\n",
              static_cast<long long>(integrator.stats().steps),
              static_cast<long long>(single.stats.steps), worst_error);
  EXPECT_EQ(integrator.stats().steps, single.stats.steps);
  EXPECT_EQ(s.x, single.state.x);
  EXPECT_EQ(s.xdot, single.state.xdot);
  EXPECT_LT(worst_error, 100.0 * tol);
  // Fewer steps than outputs: the outputs do not cut the steps.
  EXPECT_LT(integrator.stats().steps, 200);
}

// A state changed between calls is a new start: Advance() does not go on from its own steps.
TEST(Dopri5, AdvanceFromAnotherStateStartsFromIt) {
  const Model model = DoublePendulum();
  Dopri5 integrator(model);
  IntegratorOptions policy;
  policy.rtol = policy.atol = 1e-8;
  integrator.set_options(policy);
  State s = Released(model);
  integrator.Advance(&s, 0.5, 1e-3);
  State other = Released(model);
  other.t = s.t;
  integrator.Advance(&other, 1.0, 1e-3);
  const ControlledRun fresh = Controlled(
      model,
      [&] {
        State r = Released(model);
        r.t = 0.5;
        return r;
      }(),
      1.0, 1e-8);
  EXPECT_EQ(other.t, 1.0);
  EXPECT_LT(MaxDifference(other.x, fresh.state.x), 1e-12);
}

// Restart() clears the statistics, and the run after it repeats the first one bit for bit.
TEST(Dopri5, RestartStartsANewRun) {
  const Model model = DoublePendulum();
  Dopri5 integrator(model);
  IntegratorOptions policy;
  policy.rtol = policy.atol = 1e-8;
  integrator.set_options(policy);
  State first = Released(model);
  integrator.Advance(&first, 0.5, 1e-3);
  const std::int64_t steps = integrator.stats().steps;
  integrator.Restart();
  State second = Released(model);
  integrator.Advance(&second, 0.5, 1e-3);
  EXPECT_EQ(integrator.stats().steps, steps);
  EXPECT_EQ(second.x, first.x);
  EXPECT_EQ(second.xdot, first.xdot);
}

constexpr double kBreak = 0.5;  // the time at which the force below breaks

// step_rejection_test.cc's NaN force: NaN from t = kBreak on.
class NanForce final : public ForceElement {
 public:
  NanForce() : ForceElement("nan force") {}
  void AddGeneralizedForce(const Model&, const State& state,
                           Eigen::Ref<Eigen::VectorXd> f) const override {
    if (state.t >= kBreak) f(9) += std::numeric_limits<double>::quiet_NaN();
  }
};

Model PuckWithNanForce() {
  ModelBuilder builder;
  builder.AddBody(Body("puck", 1.0, Vec3::Zero(), Mat3::Identity()));
  builder.AddForceElement(std::make_unique<NanForce>());
  return std::move(builder).Build();
}

State MovingPuck(const Model& model) {
  State state(model);
  state.SetBody(BodyIndex(0), Mat3::Identity(), Vec3::Zero(), Vec3(0, 0, 1), Vec3(1, 0, 0));
  return state;
}

// step_rejection_test's ANonFiniteResultIsRejectedAndNamesTheBody for dopri5: every step whose
// stages reach kBreak is rejected, halved down to h_min (h / 2^6), and the run ends with the
// time, the body and the last state reached (moving on with its velocity: a completed step).
TEST(Dopri5, ANonFiniteResultIsRejectedAndNamesTheBodyAndTheTime) {
  const Model model = PuckWithNanForce();
  Dopri5 integrator(model);
  State state = MovingPuck(model);
  const double h = 0.03;
  try {
    for (int n = 0; n < 100; ++n) integrator.Step(&state, h);
    FAIL() << "the run did not fail";
  } catch (const NumericalError& e) {
    EXPECT_THAT(e.what(), HasSubstr("not finite"));
    EXPECT_THAT(e.what(), HasSubstr("body 'puck'"));
    EXPECT_THAT(e.what(), HasSubstr("below h_min"));
    EXPECT_THAT(e.what(), HasSubstr("Dormand-Prince 5(4)"));
    char time[64];
    std::snprintf(time, sizeof time, "t = %.9g", e.time());
    EXPECT_THAT(e.what(), HasSubstr(time));
    EXPECT_LT(e.time(), kBreak);
    EXPECT_GE(e.time(), kBreak - h / 64);
  }
  EXPECT_TRUE(state.x.allFinite() && state.xdot.allFinite());
  EXPECT_LT(state.t, kBreak);
  EXPECT_GE(state.t, kBreak - h / 64);
  EXPECT_NEAR(state.X(BodyIndex(0))(0, 3), state.t, 1e-12);
  EXPECT_GE(integrator.stats().rejected_not_finite, 7);
  EXPECT_EQ(integrator.stats().rejected_steps, integrator.stats().rejected_not_finite);
}

// The same through error control: rejected steps shrink by 4 down to h_min, and the state is the
// last one reached.
TEST(Dopri5, ANonFiniteResultUnderErrorControlEndsAtHMin) {
  const Model model = PuckWithNanForce();
  Dopri5 integrator(model);
  IntegratorOptions policy;
  policy.rtol = policy.atol = 1e-8;
  policy.h_min = 1e-6;
  integrator.set_options(policy);
  State state = MovingPuck(model);
  EXPECT_THROW(integrator.Advance(&state, 1.0, 1e-2), NumericalError);
  EXPECT_TRUE(state.x.allFinite() && state.xdot.allFinite());
  EXPECT_LT(state.t, kBreak);
  EXPECT_GE(state.t, kBreak - 4 * policy.h_min);
  EXPECT_GE(integrator.stats().rejected_not_finite, 1);
}

// A tolerance no fifth-order step above h_min reaches ends the run with the base class's message.
TEST(Dopri5, ErrorControlBelowHMinNamesTheBodyAndTheTolerance) {
  const Model model = testing::HeavyTop();
  State state = testing::SpinningTop(model);
  Dopri5 integrator(model);
  IntegratorOptions policy;
  policy.rtol = 1e-16;
  policy.atol = 1e-16;
  policy.h_min = 1e-2;
  integrator.set_options(policy);
  try {
    integrator.Advance(&state, 1.0, 0.1);
    FAIL() << "expected a NumericalError";
  } catch (const NumericalError& e) {
    EXPECT_THAT(e.what(), HasSubstr("local error estimate"));
    EXPECT_THAT(e.what(), HasSubstr("body 'top'"));
    EXPECT_THAT(e.what(), HasSubstr("below h_min"));
  }
  EXPECT_GE(integrator.stats().rejected_error, 1);
  EXPECT_TRUE(state.x.allFinite() && state.xdot.allFinite());
}

TEST(Dopri5, IsMadeByName) {
  const Model model = testing::HeavyTop();
  EXPECT_THAT(IntegratorNames(), ::testing::Contains("dopri5"));
  const std::unique_ptr<Integrator> integrator = MakeIntegrator("dopri5", model);
  EXPECT_EQ(integrator->name(), "dopri5");
  EXPECT_STREQ(integrator->label(), "Dormand-Prince 5(4)");
  EXPECT_STREQ(integrator->step_caller(), "Dopri5::Step()");
  EXPECT_EQ(integrator->order(), 5);
  State s = testing::SpinningTop(model);
  integrator->Advance(&s, 0.01, 1e-3);
  EXPECT_EQ(integrator->stats().steps, 10);
  EXPECT_NEAR(s.t, 0.01, 1e-15);
}

}  // namespace
}  // namespace orthodyn::dopri5_test
