// Stiff force elements as compliant rows (DESIGN §4): RATTLE stays stable at a step the explicit
// elements cannot take, and the explicit path fails with a message instead of a NaN.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <string>

#include "orthodyn/core/error.h"
#include "orthodyn/core/invariants.h"
#include "orthodyn/core/joint_force_elements.h"
#include "orthodyn/core/joint_space.h"
#include "orthodyn/core/model.h"
#include "orthodyn/core/state.h"
#include "orthodyn/joints/registry.h"
#include "orthodyn/solvers/joint_inputs.h"
#include "orthodyn/solvers/rattle.h"
#include "testing/spring_chain.h"

namespace orthodyn {
namespace {

constexpr int kBodies = testing::kSpringChainBodies;
constexpr double kStep = 1e-3;
constexpr double kEpsilon = std::numeric_limits<double>::epsilon();

using testing::SpringChain;

State Stretched(const Model& model) { return testing::StretchedSpringChain(model); }

class StiffChain : public ::testing::TestWithParam<double> {};

// Kinetic energy plus every element's potential (gravity, ½ k q²); dampers have none, and with
// them TotalEnergy is undefined, but this stored energy still may only fall.
double StoredEnergy(const Model& model, const State& state) {
  double E = KineticEnergy(model, state);
  for (const auto& element : model.force_elements()) E += element->PotentialEnergy(model, state);
  return E;
}

// Every compliant step is a contraction of the linear step map (rattle.h): the energy of this
// linear chain never grows, so E stays at or below E₀ up to the round-off of evaluating it (a sum
// of terms of size |E₀| and the springs' ½ k q², each rounded, over 10⁴ steps: a relative 1e-10
// is a thousandfold margin on 1e4 · ε).
void ExpectStableRun(const Model& model, const char* what) {
  State state = Stretched(model);
  const double E0 = StoredEnergy(model, state);
  double scale = std::abs(E0);
  for (const auto& element : model.force_elements()) {
    scale += std::abs(element->PotentialEnergy(model, state));
  }
  Rattle rattle(model);
  double largest = E0;
  for (int n = 0; n < 10000; ++n) {
    rattle.Step(&state, kStep);
    ASSERT_TRUE(state.x.allFinite() && state.xdot.allFinite()) << what << " at step " << n;
    if (n % 100 == 99) largest = std::max(largest, StoredEnergy(model, state));
  }
  EXPECT_NEAR(state.t, 10.0, 1e-9);
  EXPECT_EQ(rattle.stats().rejected_steps, 0) << what;
  EXPECT_LE(rattle.stats().max_position_residual, 1e-12 * kBodies) << what;
  EXPECT_LE(largest - E0, 1e-10 * scale) << what << ": E₀ = " << E0;
}

TEST_P(StiffChain, CompliantSpringsAreStableAtOneMillisecond) {
  const double k = GetParam();
  ExpectStableRun(SpringChain(k, 0.0, 1.0, ForcePath::kCompliant), "springs");
}

TEST_P(StiffChain, CompliantDampersOnOneGramBodiesAreStable) {
  // h d / m = 1e4: the explicit step's factor on a velocity is about 1 − h d / m.
  const double k = GetParam();
  ExpectStableRun(SpringChain(k, 1e4, 1e-3, ForcePath::kCompliant), "spring-dampers");
}

INSTANTIATE_TEST_SUITE_P(Stiffness, StiffChain, ::testing::Values(1e2, 1e4, 1e6, 1e8, 1e9));

// The same elements on the explicit path, at the same fixed step (no halving): Verlet is stable
// only for h √(k/m) < 2 and h d/m < 2, so the run fails; it must fail with the time and the
// element, leaving the last good state.
void ExpectExplicitFailure(const Model& model, const char* what) {
  State state = Stretched(model);
  RattleOptions options;
  options.max_step_halvings = 0;
  Rattle rattle(model, options);
  try {
    for (int n = 0; n < 10000; ++n) rattle.Step(&state, kStep);
    ADD_FAILURE() << what << ": the explicit run did not fail";
  } catch (const NumericalError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("t = "), std::string::npos) << message;
    EXPECT_FALSE(e.element().empty()) << message;
    EXPECT_NE(message.find(e.element()), std::string::npos) << message;
  }
  EXPECT_TRUE(state.x.allFinite() && state.xdot.allFinite()) << what;
  EXPECT_LT(state.t, 10.0) << what;
  EXPECT_GE(rattle.stats().rejected_steps, 1) << what;
}

TEST(StiffChainExplicit, StiffSpringsFailWithTheTimeAndTheElement) {
  for (const double k : {1e8, 1e9}) {  // h √(k/m) = 10 and 32
    ExpectExplicitFailure(SpringChain(k, 0.0, 1.0, ForcePath::kExplicit), "springs");
  }
}

TEST(StiffChainExplicit, StiffDampersFailWithTheTimeAndTheElement) {
  ExpectExplicitFailure(SpringChain(1e2, 1e4, 1e-3, ForcePath::kExplicit), "dampers");
}

// A link on a revolute joint and one on a universal joint below it, each joint with a
// spring-damper, and a point spring
// from the second link to the world: one compliant group of each kind.
Model SprungLinks() {
  const JointRegistry registry = JointRegistry::WithBuiltins();
  ModelBuilder builder;
  const Mat3 inertia = Vec3(0.1, 0.2, 0.3).asDiagonal();
  const BodyIndex a = builder.AddBody(Body("a", 1.0, Vec3(0.0, 0.0, -0.3), inertia));
  const BodyIndex b = builder.AddBody(Body("b", 2.0, Vec3(0.1, 0.0, -0.2), inertia));
  JointSpec hinge;
  hinge.name = "hinge";
  hinge.type = "revolute";
  hinge.bodies = {kWorld, a};
  hinge.axis = Vec3(0.0, 0.6, 0.8);
  const JointIndex first = builder.AddJoint(registry.Create(hinge));
  JointSpec cross;
  cross.name = "cross";
  cross.type = "universal";
  cross.bodies = {a, b};
  cross.X_PJ.col(3) = Vec3(0.0, 0.0, -0.6);
  const JointIndex second = builder.AddJoint(registry.Create(cross));
  builder.AddForceElement(std::make_unique<JointSpringDamper>("hinge spring", first, 50.0, 2.0,
                                                              Eigen::VectorXd::Zero(1)));
  builder.AddForceElement(std::make_unique<JointSpringDamper>("cross spring", second, 30.0, 1.0,
                                                              Eigen::VectorXd::Zero(2)));
  builder.AddForceElement(std::make_unique<PointSpringDamper>(
      "tether", b, Vec3(0.2, 0.1, 0.0), kWorld, Vec3(1.0, 0.5, 0.0), 80.0, 0.5, 0.7));
  return std::move(builder).Build();
}

// Newton's matrix in generalized-α uses each compliant group's Hessian contraction: the point
// spring's in closed form, the joint springs' by Joint's default differences of G. Both against
// central differences of Gᵀμ at a configuration off the manifold (Newton's iterates are), with
// the error bound of the joint conformance suite (joint_conformance.h): per difference of step
// h, |μ|₁ (M h²/6 + δ/h) with δ = 64 ε s², M = 64 s⁴, s = 1 + |x|∞, here for the test's h = 1e-5
// and the default's h = ε^(1/3) together.
TEST(CompliantRows, HessianContractionsMatchDifferencesOfTheirForces) {
  const Model model = SprungLinks();
  ASSERT_EQ(model.num_compliant_groups(), 3);
  const JointSpace space(model);
  State state(model);
  space.SetState(Eigen::Vector3d(0.4, 0.3, -0.2), Eigen::Vector3d(1.0, -0.5, 0.3), &state);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (Eigen::Index i = 0; i < state.x.size(); ++i) state.x(i) += 0.1 * uniform(rng);
  const double s = 1.0 + state.x.cwiseAbs().maxCoeff();
  const double delta = 64 * kEpsilon * s * s, third = 64 * std::pow(s, 4);
  auto bound = [&](double h) { return third * h * h / 6 + delta / h; };
  const int groups = model.num_joints() + model.num_compliant_groups();
  for (int g = model.num_joints(); g < groups; ++g) {
    const Joint& rows = model.row_group(g);
    const int n = kBodyCoords * rows.num_bodies();
    Eigen::VectorXd mu(rows.num_rows());
    for (Eigen::Index i = 0; i < mu.size(); ++i) mu(i) = uniform(rng);
    auto force = [&](const Eigen::VectorXd& x) {
      JointInputs inputs(model, groups);
      inputs.Bind(x, &state.xdot, 0.0);
      Eigen::MatrixXd G(rows.num_rows(), n);
      rows.CalcJacobian(inputs.input(g), G);
      return Eigen::VectorXd(G.transpose() * mu);
    };
    JointInputs inputs(model, groups);
    inputs.Bind(state.x, &state.xdot, 0.0);
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n);
    rows.AddHessianContraction(inputs.input(g), mu, H);
    const double h = 1e-5;
    const double tolerance = mu.lpNorm<1>() * (bound(h) + bound(std::cbrt(kEpsilon)));
    for (int k = 0; k < rows.num_bodies(); ++k) {
      const BodyIndex b = rows.bodies()[static_cast<size_t>(k)];
      if (b == kWorld) continue;
      for (int c = 0; c < kBodyCoords; ++c) {
        Eigen::VectorXd plus = state.x, minus = state.x;
        plus(kBodyCoords * b.value() + c) += h;
        minus(kBodyCoords * b.value() + c) -= h;
        const Eigen::VectorXd column = (force(plus) - force(minus)) / (2 * h);
        const double error = (H.col(kBodyCoords * k + c) - column).cwiseAbs().maxCoeff();
        EXPECT_LE(error, tolerance)
            << model.RowGroupLabel(g) << ", body " << k << ", coordinate " << c;
      }
    }
  }
}

}  // namespace
}  // namespace orthodyn
