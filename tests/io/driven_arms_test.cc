// The shared arms driven by constant joint torques through the joint-space API: a long run whose
// Newton solves sit at round-off for many steps, which a tolerance below round-off turned into
// failures. The kinova's wrist (j2s6s200_link_6) spins up to about 700 rad/s by t = 0.5 s under
// 1 N·m, h |ω| ≈ 0.7 rad per 1 ms step, where simplified Newton (matrix at x_n) contracts too
// slowly to converge in 50 iterations: RATTLE rejects such a step and takes it in halves, which
// the test reports.
#include <gtest/gtest.h>

#include <iostream>
#include <random>

#include "io/shared_robots.h"
#include "orthodyn/io/robot.h"

namespace orthodyn {
namespace {

using testing::kRobots;

// ±1 N·m with random signs from a fixed seed, so that a failure reproduces.
Eigen::VectorXd RandomSignTorques(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::bernoulli_distribution sign(0.5);
  Eigen::VectorXd tau(n);
  for (int i = 0; i < n; ++i) tau(i) = sign(rng) ? 1.0 : -1.0;
  return tau;
}

TEST(DrivenArms, ConstantTorquesForOneSecondStayOnTheManifold) {
  ORTHODYN_REQUIRE_SHARED_ROBOTS();
  for (const char* name : {"ur5_robot.urdf", "panda.urdf", "kinova.urdf", "z1.urdf"}) {
    SCOPED_TRACE(name);
    Robot robot = Robot::FromUrdfFile(kRobots / name);
    const Eigen::VectorXd tau = RandomSignTorques(robot.num_velocities(), 2024u);
    const double h = 1e-3;
    for (int n = 0; n < 1000; ++n) {
      ASSERT_NO_THROW(robot.Step(h, tau)) << "step " << n;
    }
    const IntegratorStats& stats = robot.stats();
    EXPECT_NEAR(robot.time(), 1.0, 1e-12);
    // RATTLE solves Φ = 0 to a few units of round-off of coordinates of order 1 m; 1e-9 is the
    // acceptance bound of the issue, far above that and far below any real constraint drift.
    EXPECT_LE(stats.max_position_residual, 1e-9);
    std::cout << "[ INFO     ] " << name << ": " << stats.steps << " steps, "
              << static_cast<double>(stats.newton_iterations) / static_cast<double>(stats.steps)
              << " Newton iterations per step, " << stats.rejected_steps
              << " steps rejected and halved, max |Φ| " << stats.max_position_residual << "\n";
  }
}

}  // namespace
}  // namespace orthodyn
