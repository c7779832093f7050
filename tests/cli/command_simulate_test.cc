// `orthodyn simulate` (io/cli/command_simulate.h): the step plan, the CSV, the summary, and the
// exit status 3 of a numerical failure.

#include "command_simulate.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "exit_status.h"
#include "orthodyn/io/robot.h"
#include "run_cli.h"

namespace orthodyn::cli::testing {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

std::vector<double> Row(const std::string& line) {
  std::vector<double> x;
  std::stringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');)
    x.push_back(std::strtod(cell.c_str(), nullptr));
  return x;
}

size_t Columns(const std::string& line) { return Row(line).size(); }

TEST(CliPlanSteps, MultiplesAndRemainders) {
  EXPECT_EQ(PlanSteps(1.0, 1e-3).steps, 1000);
  EXPECT_EQ(PlanSteps(1.0, 1e-3).last_step, 1e-3);
  EXPECT_EQ(PlanSteps(0.3, 0.1).steps, 3);  // 0.3 / 0.1 = 2.9999999999999996
  const StepPlan rest = PlanSteps(0.025, 0.01);
  EXPECT_EQ(rest.steps, 3);
  EXPECT_NEAR(rest.last_step, 0.005, 1e-15);
  EXPECT_THROW(PlanSteps(0.0, 1e-3), BadInput);
  EXPECT_THROW(PlanSteps(1.0, 0.0), BadInput);
  EXPECT_THROW(PlanSteps(1.0, 2.0), BadInput);
  EXPECT_THROW(PlanSteps(1e300, 1e-300), BadInput);
}

TEST(CliSimulate, OutHasAHeaderAndOneRowPerStepPlusTheStart) {
  ORTHODYN_REQUIRE_SHARED_ROBOTS();
  const std::string file = (kRobots / "ur5_robot.urdf").string();
  const std::filesystem::path out = TempPath(".csv");
  const std::string q0 = "0.1 -0.5 0.3 0 0.2 0";
  const Result r = RunCli(
      {"simulate", file, "--duration", "0.05", "--dt", "0.01", "--q0", q0, "--out", out.string()});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "") << "no progress bar when stderr is not a terminal";
  const std::vector<std::string> lines = ReadLines(out);
  ASSERT_EQ(lines.size(), 1u + 5u + 1u);  // header + duration/dt + 1 rows
  EXPECT_EQ(lines[0],
            "t,q.shoulder_pan_joint,q.shoulder_lift_joint,q.elbow_joint,q.wrist_1_joint,"
            "q.wrist_2_joint,q.wrist_3_joint,v.shoulder_pan_joint,v.shoulder_lift_joint,"
            "v.elbow_joint,v.wrist_1_joint,v.wrist_2_joint,v.wrist_3_joint");
  // the initial row: t = 0, q0 (read back from the bodies' poses, so to round-off) and v = 0
  const std::vector<double> first = Row(lines[1]);
  ASSERT_EQ(first.size(), 13u);
  const std::vector<double> q0_values = {0.1, -0.5, 0.3, 0, 0.2, 0};
  EXPECT_EQ(first[0], 0.0);
  for (size_t i = 0; i < 6; ++i) {
    EXPECT_NEAR(first[1 + i], q0_values[i], 1e-14) << i;
    EXPECT_NEAR(first[7 + i], 0.0, 1e-14) << i;
  }
  for (size_t k = 1; k < lines.size(); ++k) {
    ASSERT_EQ(Columns(lines[k]), 13u) << lines[k];
    EXPECT_NEAR(Row(lines[k])[0], 0.01 * static_cast<double>(k - 1), 1e-15);
  }
  // the last row is the state of the same run in-process, to the last digit (%.17g round-trips)
  Robot robot = Robot::FromUrdfFile(file);
  Eigen::VectorXd q(6);
  q << 0.1, -0.5, 0.3, 0, 0.2, 0;
  robot.SetState(q, Eigen::VectorXd::Zero(6));
  for (int n = 0; n < 5; ++n) robot.Step(0.01);
  const std::vector<double> last = Row(lines.back());
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(last[static_cast<size_t>(1 + i)], robot.q()(i)) << i;
    EXPECT_EQ(last[static_cast<size_t>(7 + i)], robot.v()(i)) << i;
  }

  // the summary: labelled lines, the robot first
  EXPECT_THAT(r.out, StartsWith("robot: ur5 (" + file + ")\n"));
  for (const char* label : {"\nsteps: 5\n", "\ncpu time: ", "\nwall time: ", "\nreal-time factor: ",
                            "\nmax position residual: ", "\nmax velocity residual: ",
                            "\nenergy drift: ", "\nnewton iterations per step: ",
                            "\nfactorizations: ", "\nrejected steps: 0 ", "\nstatus: ok\n"}) {
    EXPECT_THAT(r.out, HasSubstr(label)) << label;
  }
  EXPECT_THAT(r.out, HasSubstr("relative to |E0| + |W|"));
  std::filesystem::remove(out);
}

// The UR5's shoulder turns ±2π: q0 = 4 rad is written as 4, not as 4 − 2π (angles are continuous,
// not read back into (−π, π]).
TEST(CliSimulate, AnAngleBeyondPiIsWrittenAsGiven) {
  ORTHODYN_REQUIRE_SHARED_ROBOTS();
  const std::filesystem::path out = TempPath(".csv");
  const Result r = RunCli({"simulate", (kRobots / "ur5_robot.urdf").string(), "--duration", "0.01",
                           "--q0", "4 0 0 0 0 0", "--out", out.string()});
  ASSERT_EQ(r.status, 0) << r.err;
  const std::vector<std::string> lines = ReadLines(out);
  ASSERT_GE(lines.size(), 3u);
  EXPECT_NEAR(Row(lines[1])[1], 4.0, 1e-14) << lines[1];
  EXPECT_NEAR(Row(lines.back())[1], 4.0, 1e-3) << lines.back();
  std::filesystem::remove(out);
}

TEST(CliSimulate, ARemainderEndsTheRunAtTheDuration) {
  ORTHODYN_REQUIRE_SHARED_ROBOTS();
  const std::filesystem::path out = TempPath(".csv");
  const Result r = RunCli({"simulate", (kRobots / "ur5_robot.urdf").string(), "--duration", "0.025",
                           "--dt", "0.01", "--out", out.string()});
  ASSERT_EQ(r.status, 0) << r.err;
  const std::vector<std::string> lines = ReadLines(out);
  ASSERT_EQ(lines.size(), 1u + 3u + 1u);
  EXPECT_NEAR(Row(lines.back())[0], 0.025, 1e-15);
  EXPECT_THAT(r.out, HasSubstr("dt: 0.01 s (last step 0.005 s)"));
  std::filesystem::remove(out);
}

TEST(CliSimulate, FloatingBaseColumns) {
  ORTHODYN_REQUIRE_SHARED_ROBOTS();
  const std::filesystem::path out = TempPath(".csv");
  const Result r = RunCli({"simulate", (kRobots / "solo12.urdf").string(), "--floating-base",
                           "--duration", "0.01", "--dt", "0.005", "--base-pose", "0 0 0.5 0 0 0",
                           "--base-twist", "0 0 0.1 0 0 0", "--out", out.string()});
  ASSERT_EQ(r.status, 0) << r.err;
  const std::vector<std::string> lines = ReadLines(out);
  ASSERT_EQ(lines.size(), 1u + 2u + 1u);
  EXPECT_THAT(lines[0],
              HasSubstr(",base.x,base.y,base.z,base.R00,base.R01,base.R02,base.R10,base.R11,"
                        "base.R12,base.R20,base.R21,base.R22,base.wx,base.wy,base.wz,base.vx,"
                        "base.vy,base.vz"));
  EXPECT_THAT(lines[0], StartsWith("t,q.FL_HAA,"));
  EXPECT_EQ(Columns(lines[1]), 1u + 12u + 12u + 18u);
  // the initial row carries the base pose and twist as given
  EXPECT_THAT(lines[1], HasSubstr(",0,0,0.5,1,0,0,0,1,0,0,0,1,0,0,0.10000000000000001,0,0,0"));
  std::filesystem::remove(out);
}

TEST(CliSimulate, DampersAreInTheEnergyBalance) {
  ORTHODYN_REQUIRE_SHARED_ROBOTS();
  const Result r = RunCli(
      {"simulate", (kRobots / "panda.urdf").string(), "--duration", "0.01", "--dt", "0.005"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("(energy balance including damper work)"));
}

TEST(CliSimulate, NumericalFailureExitsWith3AndKeepsTheRows) {
  ORTHODYN_REQUIRE_SHARED_ROBOTS();
  // 10⁵ rad/s on the last joint with 10 ms steps: a rotation by 1000 rad per step, and still by
  // 16 rad per step after RATTLE's six halvings, for which the position constraints of the step
  // (RᵀR = I after the drift) have no solution
  const std::filesystem::path out = TempPath(".csv");
  const Result r = RunCli({"simulate", (kRobots / "ur5_robot.urdf").string(), "--dt", "0.01",
                           "--v0", "0 0 0 0 0 100000", "--out", out.string()});
  EXPECT_EQ(r.status, 3) << r.err;
  const std::vector<std::string> err = r.err_lines();
  ASSERT_EQ(err.size(), 1u) << r.err;
  EXPECT_THAT(err[0], StartsWith("orthodyn: " + (kRobots / "ur5_robot.urdf").string() + ": t = "));
  EXPECT_THAT(err[0], HasSubstr(out.string() + " keeps the 1 row written"));
  EXPECT_THAT(r.out, HasSubstr("status: numerical failure at t = 0 s"));
  const std::vector<std::string> lines = ReadLines(out);
  ASSERT_EQ(lines.size(), 2u);  // the header and the initial state
  EXPECT_THAT(lines[1], StartsWith("0,"));
  std::filesystem::remove(out);
}

// With --rtol the step follows the error estimate inside each --dt interval; the summary says so
// and reports the range of h and the rejections by cause.
TEST(CliSimulate, ErrorControlIsSelectedByRtolAndReported) {
  ORTHODYN_REQUIRE_SHARED_ROBOTS();
  const Result r = RunCli({"simulate", (kRobots / "ur5_robot.urdf").string(), "--duration", "0.1",
                           "--dt", "0.01", "--integrator", "rattle", "--rtol", "1e-6", "--atol",
                           "1e-9", "--h-min", "1e-9"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("\nintegrator: rattle (error control: rtol 1e-06, atol 1e-09)\n"));
  EXPECT_THAT(r.out, HasSubstr("\nintegrator steps: "));
  EXPECT_THAT(r.out, HasSubstr("error above tolerance "));
  EXPECT_THAT(r.out, HasSubstr("\nsteps: 10\n"));
}

TEST(CliSimulate, ANegativeToleranceIsBadInput) {
  ORTHODYN_REQUIRE_SHARED_ROBOTS();
  const Result r = RunCli({"simulate", (kRobots / "ur5_robot.urdf").string(), "--rtol", "-1"});
  EXPECT_NE(r.status, 0);
  EXPECT_THAT(r.err, HasSubstr("--rtol: must be finite and >= 0, got -1"));
  const Result unknown =
      RunCli({"simulate", (kRobots / "ur5_robot.urdf").string(), "--integrator", "euler"});
  EXPECT_NE(unknown.status, 0);
  EXPECT_THAT(unknown.err, HasSubstr("unknown integrator 'euler'"));
}

}  // namespace
}  // namespace orthodyn::cli::testing
