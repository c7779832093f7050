// Stiff force elements as compliant rows (DESIGN §4): RATTLE stays stable at a step the explicit
// elements cannot take, and the explicit path fails with a message instead of a NaN.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "orthodyn/core/error.h"
#include "orthodyn/core/invariants.h"
#include "orthodyn/core/joint_force_elements.h"
#include "orthodyn/core/joint_space.h"
#include "orthodyn/core/model.h"
#include "orthodyn/core/state.h"
#include "orthodyn/joints/registry.h"
#include "orthodyn/solvers/rattle.h"
#include "testing/spring_chain.h"

namespace orthodyn {
namespace {

constexpr int kBodies = testing::kSpringChainBodies;
constexpr double kStep = 1e-3;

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

}  // namespace
}  // namespace orthodyn
