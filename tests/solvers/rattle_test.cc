#include "orthodyn/solvers/rattle.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "orthodyn/core/error.h"
#include "testing/scenes.h"

namespace orthodyn {
namespace {

using ::testing::HasSubstr;

using testing::HeavyTop;
using testing::SpinningTop;

TEST(Rattle, AnalysesOnceAndFactorsOncePerStep) {
  const Model model = HeavyTop();
  State s = SpinningTop(model);
  Rattle rattle(model);
  for (int n = 0; n < 1000; ++n) rattle.Step(&s, 1e-3);
  const IntegratorStats& stats = rattle.stats();
  EXPECT_EQ(stats.steps, 1000);
  EXPECT_EQ(stats.symbolic_analyses, 1);
  // One factorization at x_{n+1} per step, serving that step's velocity projection and the next
  // step's Newton iteration, plus the one at the initial state.
  EXPECT_EQ(stats.numeric_factorizations, 1001);
  EXPECT_LE(stats.max_position_residual, 1e-13);
  EXPECT_LE(stats.max_velocity_residual, 1e-12);
}

TEST(Rattle, NewtonFailureReportsTimeIterationsAndResidual) {
  const Model model = HeavyTop();
  State s = SpinningTop(model);
  RattleOptions options;
  options.max_newton_iterations = 3;
  Rattle rattle(model, options);
  s.t = 0.25;
  try {
    rattle.Step(&s, 0.5);  // 10 rad per step: simplified Newton cannot converge in 3 iterations
    FAIL() << "expected a NumericalError";
  } catch (const NumericalError& e) {
    EXPECT_DOUBLE_EQ(e.time(), 0.25);
    EXPECT_EQ(e.iterations(), 3);
    EXPECT_GT(e.residual(), 1e-10);
    EXPECT_THAT(e.what(), HasSubstr("t = 0.25: RATTLE: Newton on the position constraints did not "
                                    "converge in 3 iterations"));
    EXPECT_THAT(e.element(), HasSubstr("top"));
  }
}

TEST(Rattle, RejectsAReflectedInitialState) {
  const Model model = HeavyTop();
  State s(model);
  s.X(BodyIndex(0)).col(0) *= -1.0;
  Rattle rattle(model);
  EXPECT_THROW(rattle.Step(&s, 1e-3), StateError);
}

// The full CheckState runs on the first step; the sizes are checked on every step, so a state
// swapped for one of another model later in a run is refused instead of read out of bounds.
TEST(Rattle, RejectsAStateOfTheWrongSizeOnALaterStep) {
  const Model model = HeavyTop();
  State s = SpinningTop(model);
  Rattle rattle(model);
  rattle.Step(&s, 1e-3);
  State wrong = s;
  wrong.x.conservativeResize(24);
  wrong.xdot.conservativeResize(24);
  EXPECT_THAT([&] { rattle.Step(&wrong, 1e-3); },
              ::testing::ThrowsMessage<StateError>(
                  HasSubstr("Rattle::Step(): the state does not fit the model: x has 24 entries")));
  State wrong_velocity = s;
  wrong_velocity.xdot.resize(3);
  EXPECT_THROW(rattle.Step(&wrong_velocity, 1e-3), StateError);
  rattle.Step(&s, 1e-3);  // the run goes on with the right state
  EXPECT_EQ(rattle.stats().steps, 2);
}

}  // namespace
}  // namespace orthodyn

namespace orthodyn {
namespace {

// A run after Restart() does not depend on the run before it: even from the very state the last
// run ended in, its first step refactors (the old factor belongs to the old run's time), so two
// factorizations per first step, as in a fresh Rattle.
TEST(RattleRestart, TheFirstStepOfANewRunRefactors) {
  const Model model = testing::HeavyTop();
  State s = testing::SpinningTop(model);
  Rattle fresh(model), reused(model);
  State a = s;
  for (int n = 0; n < 5; ++n) reused.Step(&a, 1e-3);
  State b = a;
  reused.Restart();
  reused.Step(&a, 1e-3);
  fresh.Step(&b, 1e-3);
  EXPECT_EQ(reused.stats().numeric_factorizations, fresh.stats().numeric_factorizations);
  EXPECT_EQ(reused.stats().numeric_factorizations, 2);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.xdot, b.xdot);
}

}  // namespace
}  // namespace orthodyn
