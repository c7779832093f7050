// `orthodyn simulate --batch N --threads T` (io/cli/simulate_batch.h): the count parser, the
// perturbed initial states, results that do not depend on T, and the batch summary.

#include "simulate_batch.h"

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "command_simulate.h"
#include "exit_status.h"
#include "orthodyn/io/robot.h"
#include "run_cli.h"

namespace orthodyn::cli::testing {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;

TEST(CliParseCount, PositiveWholeNumbers) {
  EXPECT_EQ(ParseCount("1", "--batch", "runs"), 1);
  EXPECT_EQ(ParseCount("16", "--batch", "runs"), 16);
  EXPECT_EQ(ParseCount("2147483647", "--batch", "runs"), 2147483647);
  for (const char* bad : {"0", "-3", "2.5", "abc", "", " 8", "8 ", "+8", "1e3", "0x10"}) {
    EXPECT_THAT([&] { ParseCount(bad, "--threads", "threads"); },
                ::testing::ThrowsMessage<BadInput>(StartsWith("--threads: ")))
        << "'" << bad << "'";
  }
  EXPECT_THAT([] { ParseCount("2.5", "--batch", "runs"); },
              ::testing::ThrowsMessage<BadInput>(
                  HasSubstr("--batch: expected a positive whole number (runs), got '2.5'")));
  EXPECT_THAT([] { ParseCount("0", "--batch", "runs"); },
              ::testing::ThrowsMessage<BadInput>(HasSubstr("--batch: must be at least 1")));
  EXPECT_THAT([] { ParseCount("2147483648", "--batch", "runs"); },
              ::testing::ThrowsMessage<BadInput>(HasSubstr("too large")));
}

TEST(CliPerturbedPositions, RunZeroAsGivenTheOthersWithinTheBoundAndRepeatable) {
  Eigen::VectorXd q0(6);
  q0 << 0.1, -0.5, 0.3, 0.0, 0.2, 4.0;
  EXPECT_TRUE(PerturbedPositions(q0, 0) == q0);
  double lowest = 0.0, highest = 0.0;
  for (int i = 1; i <= 1000; ++i) {
    const Eigen::VectorXd q = PerturbedPositions(q0, i);
    EXPECT_TRUE(q == PerturbedPositions(q0, i)) << "run " << i << " is drawn anew";
    const Eigen::VectorXd delta = q - q0;
    // |δ| ≤ 1e-3 up to the rounding of q0 + δ (half an ulp of |q0| ≤ 4)
    EXPECT_LE(delta.cwiseAbs().maxCoeff(), kBatchPerturbation + 4.0 * 2.3e-16) << i;
    EXPECT_GT(delta.cwiseAbs().maxCoeff(), 0.0) << i;
    lowest = std::min(lowest, delta.minCoeff());
    highest = std::max(highest, delta.maxCoeff());
  }
  // 6000 uniform draws in ±1e-3: each end's last 5 % stays empty with probability 0.95⁶⁰⁰⁰
  EXPECT_LT(lowest, -0.95 * kBatchPerturbation);
  EXPECT_GT(highest, 0.95 * kBatchPerturbation);
  EXPECT_FALSE(PerturbedPositions(q0, 1) == PerturbedPositions(q0, 2));
}

class CliSimulateBatch : public ::testing::Test {
 protected:
  void SetUp() override { ORTHODYN_REQUIRE_SHARED_ROBOTS(); }
  const std::string ur5 = (kRobots / "ur5_robot.urdf").string();
};

// Each run's final state is bitwise the same on one thread and on two (one Robot per thread,
// each reused from run to run) and the same as a fresh Robot running that state alone.
TEST_F(CliSimulateBatch, RunsAreBitwiseTheSameForOneAndTwoThreadsAndAsRunAlone) {
  SimulateArguments args;
  args.robot.file = ur5;
  args.duration = 0.05;
  args.dt = 0.01;
  const StepPlan plan = PlanSteps(args.duration, args.dt);
  Eigen::VectorXd q0(6), v0(6);
  q0 << 0.1, -0.5, 0.3, 0, 0.2, 0;
  v0 << 0.3, 0, -0.2, 0, 0, 1;
  constexpr int kRuns = 5;
  const BatchOutcome one =
      SimulateBatch(args, plan, BaseState{}, LoadRobot(args.robot), q0, v0, kRuns, 1);
  const BatchOutcome two =
      SimulateBatch(args, plan, BaseState{}, LoadRobot(args.robot), q0, v0, kRuns, 2);
  EXPECT_EQ(one.threads, 1);
  EXPECT_EQ(two.threads, 2);
  for (int i = 0; i < kRuns; ++i) {
    const BatchRunOutcome& a = one.runs[static_cast<size_t>(i)];
    const BatchRunOutcome& b = two.runs[static_cast<size_t>(i)];
    ASSERT_EQ(a.status, kExitOk) << a.message;
    ASSERT_EQ(b.status, kExitOk) << b.message;
    EXPECT_EQ(a.steps, 5);
    EXPECT_TRUE(a.q == b.q) << "run " << i << ": " << (a.q - b.q).cwiseAbs().maxCoeff();
    EXPECT_EQ(a.t, b.t);
    EXPECT_EQ(a.energy.max_drift, b.energy.max_drift) << i;
    Robot alone = Robot::FromUrdfFile(ur5);
    alone.SetState(PerturbedPositions(q0, i), v0);
    for (int n = 0; n < 5; ++n) alone.Step(args.dt);
    EXPECT_TRUE(a.q == alone.q()) << "run " << i << ": " << (a.q - alone.q()).cwiseAbs().maxCoeff();
  }
  EXPECT_FALSE(one.runs[0].q == one.runs[1].q);
}

TEST_F(CliSimulateBatch, SummaryNamesTheRunsTheThreadsAndTheSpread) {
  const Result r = RunCli({"simulate", ur5, "--duration", "0.02", "--dt", "0.01", "--q0",
                           "0.1 -0.5 0.3 0 0.2 0", "--batch", "3", "--threads", "2"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_THAT(r.out, StartsWith("robot: ur5 (" + ur5 + ")\n"));
  for (const char* label :
       {"\nbatch: 3 runs on 2 threads, q0 perturbed by up to ±0.001 per coordinate (run 0 as "
        "given)\n",
        "\nstatus: ok\n", "\nsteps: 6 (all runs)\n", "\nsimulated time: 0.06 s (all runs)\n",
        "\ncpu time: ", "\nwall time: ", "\nsimulated time per wall second: ",
        "\nmax position residual: ", "\nrejected steps: 0 (all runs)\n",
        "\nfinal q over the 3 finished runs (min .. max, spread):\n  shoulder_pan_joint: ",
        "\n  wrist_3_joint: "}) {
    EXPECT_THAT(r.out, HasSubstr(label)) << label;
  }
  // the same runs on one thread: the same summary but for the thread count and the timings
  const Result serial = RunCli({"simulate", ur5, "--duration", "0.02", "--dt", "0.01", "--q0",
                                "0.1 -0.5 0.3 0 0.2 0", "--batch", "3", "--threads", "1"});
  ASSERT_EQ(serial.status, 0) << serial.err;
  auto without_timings = [](const std::string& text) {
    std::string kept;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) {
      if (line.rfind("cpu time:", 0) == 0 || line.rfind("wall time:", 0) == 0 ||
          line.rfind("simulated time per wall second:", 0) == 0 || line.rfind("batch:", 0) == 0) {
        continue;
      }
      kept += line + "\n";
    }
    return kept;
  };
  EXPECT_EQ(without_timings(serial.out), without_timings(r.out));
  EXPECT_THAT(serial.out, HasSubstr("\nbatch: 3 runs on 1 thread, "));
}

TEST_F(CliSimulateBatch, ThreadsDefaultToTheHardwareAndNeverExceedTheRuns) {
  const int hardware = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  const Result r = RunCli({"simulate", ur5, "--duration", "0.01", "--dt", "0.01", "--batch", "2"});
  ASSERT_EQ(r.status, 0) << r.err;
  const int expected = std::min(hardware, 2);
  EXPECT_THAT(r.out, HasSubstr(fmt::format("\nbatch: 2 runs on {} thread{},", expected,
                                           expected == 1 ? "" : "s")));
  const Result many = RunCli(
      {"simulate", ur5, "--duration", "0.01", "--dt", "0.01", "--batch", "2", "--threads", "64"});
  ASSERT_EQ(many.status, 0) << many.err;
  EXPECT_THAT(many.out, HasSubstr("\nbatch: 2 runs on 2 threads,"));
}

TEST_F(CliSimulateBatch, BatchOfOneIsThePlainRun) {
  const Result r = RunCli(
      {"simulate", ur5, "--duration", "0.02", "--dt", "0.01", "--batch", "1", "--threads", "2"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.out, Not(HasSubstr("\nbatch:")));
  EXPECT_THAT(r.out, HasSubstr("\nreal-time factor: "));
  EXPECT_THAT(r.out, HasSubstr("\nsteps: 2\n"));
}

TEST_F(CliSimulateBatch, FailedRunsAreListedWithTheirReasonAndExitWith3) {
  // 10⁵ rad/s on the last joint with 10 ms steps: every run fails in its first step (as in
  // CliSimulate.NumericalFailureExitsWith3AndKeepsTheRows)
  const Result r = RunCli({"simulate", ur5, "--dt", "0.01", "--v0", "0 0 0 0 0 100000", "--batch",
                           "3", "--threads", "2"});
  EXPECT_EQ(r.status, 3) << r.err;
  const std::vector<std::string> err = r.err_lines();
  ASSERT_EQ(err.size(), 1u) << r.err;
  EXPECT_THAT(err[0], StartsWith("orthodyn: " + ur5 + ": 3 of 3 runs failed; run 0: t = 0: "));
  EXPECT_THAT(r.out, HasSubstr("\nstatus: 3 of 3 runs failed\n"));
  for (const char* run : {"\nfailed run 0: t = 0: RATTLE: Newton",
                          "\nfailed run 1: t = 0: ", "\nfailed run 2: t = 0: "}) {
    EXPECT_THAT(r.out, HasSubstr(run)) << run;
  }
  EXPECT_THAT(r.out, HasSubstr("\nsteps: 0 (all runs)\n"));
  EXPECT_THAT(r.out, Not(HasSubstr("final q over")));
}

}  // namespace
}  // namespace orthodyn::cli::testing
