// `orthodyn dynamics` (io/cli/command_dynamics.h): its JSON against Robot::ForwardDynamics called
// in-process, which checks the plumbing, the joint order and the number formatting at once.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "orthodyn/core/math.h"
#include "orthodyn/io/robot.h"
#include "run_cli.h"

namespace orthodyn::cli::testing {
namespace {

using ::testing::HasSubstr;

// The array after "key": in a one-line JSON object of flat arrays (what `dynamics` prints).
std::string JsonArray(const std::string& json, const std::string& key) {
  const std::string open = "\"" + key + "\": [";
  const size_t begin = json.find(open);
  if (begin == std::string::npos) return "<missing>";
  const size_t end = json.find(']', begin);
  return json.substr(begin + open.size(), end - begin - open.size());
}

Eigen::VectorXd JsonNumbers(const std::string& json, const std::string& key) {
  const std::string text = JsonArray(json, key);
  std::vector<double> x;
  const char* p = text.c_str();
  while (*p != '\0') {
    char* end = nullptr;
    x.push_back(std::strtod(p, &end));
    if (end == p) return Eigen::VectorXd();  // not a number: fails the size check
    p = end;
    while (*p == ',' || *p == ' ') ++p;
  }
  return Eigen::Map<const Eigen::VectorXd>(x.data(), static_cast<Eigen::Index>(x.size()));
}

std::vector<std::string> JsonStrings(const std::string& json, const std::string& key) {
  const std::string text = JsonArray(json, key);
  std::vector<std::string> names;
  for (size_t i = text.find('"'); i != std::string::npos; i = text.find('"', i)) {
    const size_t end = text.find('"', i + 1);
    names.push_back(text.substr(i + 1, end - i - 1));
    i = end + 1;
  }
  return names;
}

double RelativeError(const Eigen::VectorXd& got, const Eigen::VectorXd& want) {
  return (got - want).lpNorm<Eigen::Infinity>() / std::max(1e-300, want.lpNorm<Eigen::Infinity>());
}

TEST(CliDynamics, Ur5MatchesForwardDynamicsInProcess) {
  ORTHODYN_REQUIRE_SHARED_ROBOTS();
  const std::string file = (kRobots / "ur5_robot.urdf").string();
  Eigen::VectorXd q(6), v(6), tau(6);
  q << 0.3, -1.1, 0.7, 1.9, -0.4, 2.2;
  v << 0.5, -0.2, 1.3, 0.1, -0.9, 0.25;
  tau << 10.0, -25.0, 7.5, 1.0, -0.5, 0.125;
  // separators mixed on purpose: commas, spaces, both, and blanks around the list
  const Result r = RunCli({"dynamics", file, "--q", Numbers(q), "--v", " " + Numbers(v, ", ") + " ",
                           "--tau", Numbers(tau, ",")});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << "one line";
  EXPECT_EQ(r.out.front(), '{');

  Robot robot = Robot::FromUrdfFile(file);
  const Eigen::VectorXd want = robot.ForwardDynamics(q, v, tau);
  EXPECT_EQ(JsonStrings(r.out, "joints"), robot.joint_names());
  const Eigen::VectorXd got = JsonNumbers(r.out, "qdd");
  ASSERT_EQ(got.size(), want.size()) << r.out;
  EXPECT_LE(RelativeError(got, want), 1e-12)
      << "got  " << got.transpose() << "\nwant " << want.transpose();
  EXPECT_THAT(r.out, ::testing::Not(HasSubstr("base_acceleration")));
}

TEST(CliDynamics, Solo12FloatingBasePrintsTheBaseAcceleration) {
  ORTHODYN_REQUIRE_SHARED_ROBOTS();
  const std::string file = (kRobots / "solo12.urdf").string();
  Eigen::VectorXd q(12), v(12), tau(12);
  for (int i = 0; i < 12; ++i) {
    q(i) = 0.1 * (i % 3) - 0.2 * (i % 2);
    v(i) = 0.05 * (i - 6);
    tau(i) = 0.01 * (i % 4);
  }
  const Vec3 p(0.1, -0.2, 0.35), rpy(0.1, -0.3, 0.8), omega(0.2, -0.1, 0.5), vel(0.3, 0.0, -0.1);
  const Result r =
      RunCli({"dynamics", file, "--floating-base", "--q", Numbers(q), "--v", Numbers(v), "--tau",
              Numbers(tau), "--base-pose", Numbers(p) + " " + Numbers(rpy), "--base-twist",
              Numbers(omega) + "," + Numbers(vel, ",")});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("\"base_acceleration\": {\"omega_dot\": ["));

  RobotOptions options;
  options.urdf.floating_base = true;
  Robot robot = Robot::FromUrdfFile(file, options);
  ASSERT_TRUE(robot.floating_base());
  BasePose pose;
  pose.R = RotationFromRpy(rpy);
  pose.p = p;
  BaseTwist twist;
  twist.omega = omega;
  twist.v = vel;
  BaseAcceleration acceleration;
  const Eigen::VectorXd want = robot.ForwardDynamics(q, v, tau, pose, twist, &acceleration);
  EXPECT_EQ(JsonStrings(r.out, "joints"), robot.joint_names());
  const Eigen::VectorXd got = JsonNumbers(r.out, "qdd");
  ASSERT_EQ(got.size(), 12) << r.out;
  EXPECT_LE(RelativeError(got, want), 1e-12);
  const Eigen::VectorXd omega_dot = JsonNumbers(r.out, "omega_dot");
  const Eigen::VectorXd v_dot = JsonNumbers(r.out, "v_dot");
  ASSERT_EQ(omega_dot.size(), 3) << r.out;
  ASSERT_EQ(v_dot.size(), 3) << r.out;
  EXPECT_LE(RelativeError(omega_dot, acceleration.omega_dot), 1e-12);
  EXPECT_LE(RelativeError(v_dot, acceleration.v_dot), 1e-12);
}

TEST(CliDynamics, BasePoseAsAMatrixEqualsTheRpyForm) {
  ORTHODYN_REQUIRE_SHARED_ROBOTS();
  const std::string file = (kRobots / "solo12.urdf").string();
  const std::string zeros = "0 0 0 0 0 0 0 0 0 0 0 0";
  // yaw = π/2 about z: R = [0 -1 0; 1 0 0; 0 0 1]
  const Result rpy = RunCli({"dynamics", file, "--floating-base", "--q", zeros, "--v", zeros,
                             "--tau", zeros, "--base-pose", "0 0 0.3 0 0 1.5707963267948966"});
  const Result matrix = RunCli({"dynamics", file, "--floating-base", "--q", zeros, "--v", zeros,
                                "--tau", zeros, "--base-pose", "0 0 0.3  0 -1 0  1 0 0  0 0 1"});
  ASSERT_EQ(rpy.status, 0) << rpy.err;
  ASSERT_EQ(matrix.status, 0) << matrix.err;
  const Eigen::VectorXd a = JsonNumbers(rpy.out, "v_dot"), b = JsonNumbers(matrix.out, "v_dot");
  ASSERT_EQ(a.size(), 3);
  ASSERT_EQ(b.size(), 3);
  EXPECT_LE((a - b).lpNorm<Eigen::Infinity>(), 1e-9 * (1.0 + a.lpNorm<Eigen::Infinity>()));
}

}  // namespace
}  // namespace orthodyn::cli::testing
