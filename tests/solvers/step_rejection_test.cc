// Every failure mode of a step (DESIGN §4, step rejection): Newton divergence, a failed
// factorization, a non-finite result and a step below h_min each give their own message with the
// time and the element, and leave the last good state, never a non-finite one.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "orthodyn/core/error.h"
#include "orthodyn/core/force_element.h"
#include "orthodyn/core/model.h"
#include "orthodyn/core/state.h"
#include "orthodyn/solvers/integrator.h"
#include "orthodyn/solvers/rattle.h"
#include "testing/scenes.h"

namespace orthodyn {
namespace {

using ::testing::HasSubstr;

constexpr double kBreak = 0.5;  // the time at which the faulty elements below break

// Keeps a body's origin at height 0 (one row, Φ = a_z); from t = kBreak on its Jacobian row
// vanishes, so the constraint matrix at a later time cannot be factored.
class VanishingPlane final : public Joint {
 public:
  explicit VanishingPlane(BodyIndex body) : Joint(Spec(body)) {}
  std::string_view type_name() const override { return "test.vanishing_plane"; }
  int num_rows() const override { return 1; }

 private:
  static JointSpec Spec(BodyIndex body) {
    JointSpec spec;
    spec.name = "plane";
    spec.type = "test.vanishing_plane";
    spec.bodies = {body};
    return spec;
  }
  void DoCalcResidual(const JointInput& in, Eigen::Ref<Eigen::VectorXd> phi) const override {
    phi(0) = in.X(0)(2, 3);
  }
  void DoCalcJacobian(const JointInput& in, Eigen::Ref<Eigen::MatrixXd> G) const override {
    G.setZero();
    if (in.t < kBreak) G(0, 11) = 1.0;
  }
  void DoCalcGamma(const JointInput&, Eigen::Ref<Eigen::VectorXd> gamma) const override {
    gamma.setZero();
  }
};

// A force that is NaN from t = kBreak on: the velocities at the end of such a step are not finite.
class NanForce final : public ForceElement {
 public:
  NanForce() : ForceElement("nan force") {}
  void AddGeneralizedForce(const Model&, const State& state,
                           Eigen::Ref<Eigen::VectorXd> f) const override {
    if (state.t >= kBreak) f(9) += std::numeric_limits<double>::quiet_NaN();
  }
};

Model SlidingBody(bool vanishing_plane, bool nan_force) {
  ModelBuilder builder;
  const BodyIndex body = builder.AddBody(Body("puck", 1.0, Vec3::Zero(), Mat3::Identity()));
  if (vanishing_plane) builder.AddJoint(std::make_unique<VanishingPlane>(body));
  if (nan_force) builder.AddForceElement(std::make_unique<NanForce>());
  return std::move(builder).Build();
}

State Moving(const Model& model) {
  State state(model);
  state.SetBody(BodyIndex(0), Mat3::Identity(), Vec3::Zero(), Vec3(0, 0, 1), Vec3(1, 0, 0));
  return state;
}

constexpr double kStep = 0.03;
constexpr double kMinStep = kStep / 64;  // the default h_min: 6 halvings

// Steps of kStep until the run fails; returns the exception, and checks that the state is the
// last one reached: the halves that succeeded before the failing one, as far as h_min allows.
NumericalError RunUntilFailure(const Model& model, Rattle* rattle) {
  State state = Moving(model);
  for (int n = 0; n < 100; ++n) {
    try {
      rattle->Step(&state, kStep);
    } catch (const NumericalError& e) {
      EXPECT_TRUE(state.x.allFinite() && state.xdot.allFinite());
      EXPECT_LT(state.t, kBreak);
      EXPECT_GE(state.t, kBreak - kMinStep);
      // It moves on with its velocity: the state is that of a completed step, not a partial one.
      EXPECT_NEAR(state.X(BodyIndex(0))(0, 3), state.t, 1e-12);
      return e;
    }
  }
  ADD_FAILURE() << "the run did not fail";
  return NumericalError("", 0.0, "");
}

TEST(StepRejection, AFailedFactorizationIsRejectedDownToHMin) {
  const Model model = SlidingBody(true, false);
  Rattle rattle(model);
  const NumericalError e = RunUntilFailure(model, &rattle);
  EXPECT_THAT(e.what(), HasSubstr("the factorization at the end of the step failed"));
  EXPECT_THAT(e.what(), HasSubstr("joint 'plane'"));
  EXPECT_THAT(e.what(), HasSubstr("below h_min"));
  EXPECT_EQ(e.element(), "joint 'plane'");
  EXPECT_LT(e.time(), kBreak);
  // Rejected at 0.03 and at every halving down to 0.03 / 2^6 (the default h_min), each of the
  // steps that straddle kBreak.
  EXPECT_GE(rattle.stats().rejected_factorization, 7);
  EXPECT_EQ(rattle.stats().rejected_steps, rattle.stats().rejected_factorization);
}

TEST(StepRejection, ANonFiniteResultIsRejectedAndNamesTheBody) {
  const Model model = SlidingBody(false, true);
  Rattle rattle(model);
  const NumericalError e = RunUntilFailure(model, &rattle);
  EXPECT_THAT(e.what(), HasSubstr("not finite"));
  EXPECT_THAT(e.what(), HasSubstr("body 'puck'"));
  EXPECT_GE(rattle.stats().rejected_not_finite, 7);
}

TEST(StepRejection, NewtonDivergenceBelowHMinNamesTheRow) {
  const Model model = testing::HeavyTop();
  State state = testing::SpinningTop(model);
  const State start = state;
  RattleOptions options;
  options.max_newton_iterations = 2;
  Rattle rattle(model, options);
  IntegratorOptions policy = rattle.options();
  policy.h_min = 0.1;  // 2 rad per step at the smallest: Newton needs more than 2 iterations
  rattle.set_options(policy);
  try {
    rattle.Step(&state, 0.4);
    FAIL() << "expected a NumericalError";
  } catch (const NumericalError& e) {
    EXPECT_THAT(e.what(), HasSubstr("Newton on the position constraints did not converge"));
    EXPECT_THAT(e.what(), HasSubstr("below h_min = 0.1"));
    EXPECT_THAT(e.element(), HasSubstr("top"));
    EXPECT_GT(e.residual(), 0.0);
  }
  // Rejected at 0.4 and 0.2; the failed half at 0.1 ends the run where it started or one half on.
  EXPECT_GE(rattle.stats().rejected_newton, 2);
  EXPECT_TRUE(state.x.allFinite() && state.xdot.allFinite());
  EXPECT_TRUE(state.t == start.t || state.t == start.t + 0.1 || state.t == start.t + 0.2 ||
              state.t == start.t + 0.3);
}

TEST(StepRejection, ErrorControlBelowHMinNamesTheBodyAndTheTolerance) {
  const Model model = testing::HeavyTop();
  State state = testing::SpinningTop(model);
  Rattle rattle(model);
  IntegratorOptions policy;
  policy.rtol = 1e-14;  // unreachable for a second-order method at h ≥ h_min
  policy.atol = 1e-14;
  policy.h_min = 1e-3;
  rattle.set_options(policy);
  try {
    rattle.Advance(&state, 1.0, 1e-2);
    FAIL() << "expected a NumericalError";
  } catch (const NumericalError& e) {
    EXPECT_THAT(e.what(), HasSubstr("local error estimate"));
    EXPECT_THAT(e.what(), HasSubstr("body 'top'"));
    EXPECT_THAT(e.what(), HasSubstr("below h_min"));
  }
  EXPECT_GE(rattle.stats().rejected_error, 1);
  EXPECT_TRUE(state.x.allFinite() && state.xdot.allFinite());
}

}  // namespace
}  // namespace orthodyn
