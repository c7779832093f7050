// Batch runs (solvers/include/orthodyn/solvers/batch.h): dynamic distribution over threads,
// results independent of the thread count, and one failed run not stopping the others.

#include "orthodyn/solvers/batch.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <limits>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

#include "orthodyn/core/error.h"
#include "orthodyn/core/joint_space.h"
#include "orthodyn/core/model.h"
#include "testing/revolute_chain.h"

namespace orthodyn {
namespace {

using ::testing::HasSubstr;

constexpr int kBatchChainLinks = 4;

// Run i: the chain displaced by an amount that depends on i, and moving.
State BatchChainState(const Model& model, int i) {
  const JointSpace space(model);
  State s(model);
  Eigen::VectorXd q = Eigen::VectorXd::Constant(space.num_positions(), 0.01 * (i + 1));
  q(0) = 0.3 + 0.05 * i;
  const Eigen::VectorXd v = Eigen::VectorXd::LinSpaced(space.num_velocities(), -0.5, 0.5 + 0.1 * i);
  space.SetState(q, v, &s);
  return s;
}

BatchOptions ShortRuns(int threads) {
  BatchOptions options;
  options.duration = 0.025;
  options.h = 1e-3;
  options.num_threads = threads;
  return options;
}

// The reference: the state run alone with a new integrator, the step plan written out.
State RunAlone(const Model& model, State s, const BatchOptions& options) {
  Rattle rattle(model, options.rattle, options.workspace);
  for (int n = 0; n < 25; ++n) rattle.Step(&s, options.h);
  return s;
}

// Bitwise: the same operations on the same numbers in the same order give the same doubles; the
// thread that runs them cannot change a digit.
void ExpectSameState(const State& a, const State& b, int run) {
  EXPECT_EQ(a.t, b.t) << "run " << run;
  ASSERT_EQ(a.x.size(), b.x.size()) << "run " << run;
  EXPECT_TRUE(a.x == b.x) << "run " << run << ": x differs by "
                          << (a.x - b.x).cwiseAbs().maxCoeff();
  EXPECT_TRUE(a.xdot == b.xdot) << "run " << run << ": xdot differs by "
                                << (a.xdot - b.xdot).cwiseAbs().maxCoeff();
  EXPECT_TRUE(a.reference_positions == b.reference_positions) << "run " << run;
}

TEST(RunBatch, ResultsAreBitwiseTheSameForOneAndTwoThreadsAndAsRunAlone) {
  const Model model = testing::RevoluteChain(kBatchChainLinks);
  constexpr int kRuns = 7;  // odd, so the two threads cannot take turns evenly
  auto initial = [&model](int i) { return BatchChainState(model, i); };
  const BatchResult one = RunBatch(model, kRuns, initial, ShortRuns(1));
  const BatchResult two = RunBatch(model, kRuns, initial, ShortRuns(2));
  EXPECT_EQ(one.num_threads, 1);
  EXPECT_EQ(two.num_threads, 2);
  ASSERT_EQ(one.runs.size(), static_cast<size_t>(kRuns));
  ASSERT_EQ(two.runs.size(), static_cast<size_t>(kRuns));
  for (int i = 0; i < kRuns; ++i) {
    const BatchRun& a = one.runs[static_cast<size_t>(i)];
    const BatchRun& b = two.runs[static_cast<size_t>(i)];
    ASSERT_TRUE(a.ok()) << a.message;
    ASSERT_TRUE(b.ok()) << b.message;
    EXPECT_EQ(a.steps, 25);
    EXPECT_EQ(b.steps, 25);
    ExpectSameState(a.state, b.state, i);
    EXPECT_EQ(a.stats.newton_iterations, b.stats.newton_iterations) << i;
    EXPECT_EQ(a.stats.max_position_residual, b.stats.max_position_residual) << i;
    EXPECT_EQ(a.stats.max_energy_error, b.stats.max_energy_error) << i;
    ExpectSameState(a.state, RunAlone(model, BatchChainState(model, i), ShortRuns(1)), i);
  }
  // the runs differ from each other: the comparison above is not between copies of one run
  EXPECT_FALSE(one.runs[0].state.x == one.runs[1].state.x);
}

TEST(RunBatch, AFailedRunIsReportedAndTheOthersFinish) {
  const Model model = testing::RevoluteChain(kBatchChainLinks);
  constexpr int kRuns = 6;
  constexpr int kNoState = 1, kWrongSize = 2, kSpinning = 4;
  auto initial = [&model](int i) {
    if (i == kNoState) throw std::runtime_error("no initial state for this run");
    if (i == kWrongSize) return State(kBatchChainLinks - 1);
    State s = BatchChainState(model, i);
    if (i == kSpinning) {
      // 10⁶ rad/s on the first joint: 1000 rad per step, still 15 rad after RATTLE's six
      // halvings, for which the step's position constraints have no solution
      const JointSpace space(model);
      Eigen::VectorXd q = Eigen::VectorXd::Zero(space.num_positions());
      Eigen::VectorXd v = Eigen::VectorXd::Zero(space.num_velocities());
      v(0) = 1e6;
      space.SetState(q, v, &s);
    }
    return s;
  };
  for (const int threads : {1, 2}) {
    SCOPED_TRACE(threads);
    const BatchResult batch = RunBatch(model, kRuns, initial, ShortRuns(threads));
    EXPECT_EQ(batch.num_failed(), 3);
    for (int i = 0; i < kRuns; ++i) {
      const BatchRun& run = batch.runs[static_cast<size_t>(i)];
      if (i == kNoState) {
        EXPECT_FALSE(run.ok());
        EXPECT_EQ(run.message, "no initial state for this run");
        EXPECT_EQ(run.steps, 0);
        EXPECT_EQ(run.state.num_bodies(), 0);
      } else if (i == kWrongSize) {
        EXPECT_FALSE(run.ok());
        EXPECT_THROW(std::rethrow_exception(run.error), StateError);
        EXPECT_THAT(run.message, HasSubstr("Rattle::Step()"));
      } else if (i == kSpinning) {
        EXPECT_FALSE(run.ok());
        EXPECT_THROW(std::rethrow_exception(run.error), NumericalError);
        EXPECT_THAT(run.message, HasSubstr("did not converge"));
        EXPECT_EQ(run.steps, 0);
        EXPECT_EQ(run.stats.rejected_steps, 7) << "the step and its six halvings";
        EXPECT_EQ(run.state.t, 0.0) << "the last state reached";
      } else {
        ASSERT_TRUE(run.ok()) << i << ": " << run.message;
        ExpectSameState(run.state, RunAlone(model, BatchChainState(model, i), ShortRuns(1)), i);
      }
    }
  }
}

TEST(RunBatch, TheLastStepEndsTheRunAtTheDuration) {
  const Model model = testing::RevoluteChain(2);
  BatchOptions options = ShortRuns(1);
  options.duration = 0.0105;  // ten steps of 1 ms and one of 0.5 ms
  const BatchResult batch = RunBatch(model, {BatchChainState(model, 0)}, options);
  ASSERT_TRUE(batch.runs[0].ok()) << batch.runs[0].message;
  EXPECT_EQ(batch.runs[0].steps, 11);
  EXPECT_NEAR(batch.runs[0].state.t, 0.0105, 4 * std::numeric_limits<double>::epsilon() * 0.0105);
}

TEST(RunBatch, BadArgumentsNameTheArgument) {
  const Model model = testing::RevoluteChain(2);
  auto initial = [&model](int i) { return BatchChainState(model, i); };
  auto expect_bad = [&](int runs, const BatchOptions& options, const char* what) {
    EXPECT_THAT([&] { RunBatch(model, runs, initial, options); },
                ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr(what)));
  };
  expect_bad(-1, ShortRuns(1), "number of runs must not be negative, got -1");
  expect_bad(2, ShortRuns(-2), "num_threads must not be negative");
  BatchOptions options = ShortRuns(1);
  options.h = 0.0;
  expect_bad(2, options, "step h must be positive");
  options = ShortRuns(1);
  options.duration = -1.0;
  expect_bad(2, options, "duration must be positive");
  options = ShortRuns(1);
  options.h = 1.0;
  expect_bad(2, options, "longer than the duration");
  EXPECT_TRUE(RunBatch(model, 0, initial, ShortRuns(2)).runs.empty());
}

TEST(ForEachRun, EveryRunOnceOnAtMostTheRunsThreads) {
  for (const int threads : {1, 2, 5}) {
    constexpr int kRuns = 3;
    std::vector<std::atomic<int>> calls(kRuns);
    std::atomic<int> workers{0};
    std::vector<std::thread::id> ids(kRuns);
    const std::vector<std::exception_ptr> errors =
        ForEachRun(kRuns, threads, [&](int /*worker*/) -> BatchRunFunction {
          ++workers;
          return [&](int i) {
            ++calls[static_cast<size_t>(i)];
            ids[static_cast<size_t>(i)] = std::this_thread::get_id();
            if (i == 1) throw std::out_of_range("run 1 fails");
          };
        });
    EXPECT_EQ(workers.load(), std::min(threads, kRuns));
    ASSERT_EQ(errors.size(), static_cast<size_t>(kRuns));
    for (int i = 0; i < kRuns; ++i) EXPECT_EQ(calls[static_cast<size_t>(i)].load(), 1) << i;
    EXPECT_FALSE(errors[0]);
    EXPECT_THROW(std::rethrow_exception(errors[1]), std::out_of_range);
    EXPECT_FALSE(errors[2]);
    if (threads == 1) {
      for (const std::thread::id& id : ids) EXPECT_EQ(id, std::this_thread::get_id());
    }
  }
}

TEST(ForEachRun, AWorkerThatCannotStartLeavesItsRunsToTheOthers) {
  constexpr int kRuns = 8;
  std::vector<std::atomic<int>> calls(kRuns);
  const std::vector<std::exception_ptr> errors =
      ForEachRun(kRuns, 2, [&](int worker) -> BatchRunFunction {
        if (worker == 1) throw std::runtime_error("no memory for worker 1");
        return [&](int i) { ++calls[static_cast<size_t>(i)]; };
      });
  for (int i = 0; i < kRuns; ++i) {
    EXPECT_FALSE(errors[static_cast<size_t>(i)]) << i;
    EXPECT_EQ(calls[static_cast<size_t>(i)].load(), 1) << i;
  }
  // when no worker can start, every run says why
  const std::vector<std::exception_ptr> none =
      ForEachRun(3, 2, [](int) -> BatchRunFunction { throw std::runtime_error("no memory"); });
  for (const std::exception_ptr& e : none) {
    EXPECT_THAT([&] { std::rethrow_exception(e); },
                ::testing::ThrowsMessage<std::runtime_error>(HasSubstr("no memory")));
  }
}

TEST(ForEachRun, ThreadCount) {
  EXPECT_EQ(BatchThreadCount(10, 3), 3);
  EXPECT_EQ(BatchThreadCount(2, 8), 2);
  EXPECT_EQ(BatchThreadCount(0, 4), 0);
  const int hardware = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  EXPECT_EQ(BatchThreadCount(1000, 0), std::min(hardware, 1000));
  EXPECT_THROW(ForEachRun(-1, 1, [](int) { return BatchRunFunction([](int) {}); }),
               std::invalid_argument);
  EXPECT_THROW(ForEachRun(1, -1, [](int) { return BatchRunFunction([](int) {}); }),
               std::invalid_argument);
}

}  // namespace
}  // namespace orthodyn
