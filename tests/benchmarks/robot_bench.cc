// Robot/ForwardDynamics/<name> and Robot/Step/<name> for every URDF in the shared robots folder,
// the bundled arm and chain10 (bench_robots.h): the joint-space API end to end (URDF-order q, v, τ
// in; q̈ out; one RATTLE step at 1 ms), the numbers to compare with joint-space engines. Every
// robot, the legged ones too, has a fixed base and no <mimic> coupling, so that each Robot/X
// measures the system Peer/MuJoCo/X simulates (mujoco_peer_bench.h), registered next to it.
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <algorithm>
#include <string>

#include "bench_robots.h"
#include "mujoco_peer_bench.h"
#include "orthodyn/io/robot.h"

namespace orthodyn::bench {
namespace {

void Describe(const Robot& robot, benchmark::State& bench) {
  bench.counters["dof"] = robot.num_dofs();
  bench.counters["bodies"] = robot.model().num_bodies();
}

void BM_RobotForwardDynamics(benchmark::State& bench, const RobotCase& c) {
  const Robot robot = LoadRobot(c);
  Eigen::VectorXd q, v, tau;
  RandomInputs(robot, &q, &v, &tau);
  for (auto _ : bench) {
    benchmark::DoNotOptimize(robot.ForwardDynamics(q, v, tau));
  }
  Describe(robot, bench);
}

void BM_RobotStep(benchmark::State& bench, const RobotCase& c) {
  Robot robot = LoadRobot(c);
  Eigen::VectorXd q, v, tau;
  RandomInputs(robot, &q, &v, &tau);
  robot.SetState(q, v);
  tau.setZero();
  // Restart every 1000 steps (1 s of motion), so that a long benchmark run measures the same
  // kind of motion, not a robot that has swung for minutes. A restart clears the integrator's
  // statistics, so the counters sum them over the windows: the last window alone is a partial
  // one, whose Newton count depends on how far into the motion the run happened to stop.
  int steps = 0;
  IntegratorStats total;
  const auto add_window = [&] {
    const IntegratorStats& window = robot.stats();
    total.steps += window.steps;
    total.rejected_steps += window.rejected_steps;
    total.newton_iterations += window.newton_iterations;
    total.numeric_factorizations += window.numeric_factorizations;
  };
  for (auto _ : bench) {
    robot.Step(1e-3, tau);
    if (++steps == 1000) {
      bench.PauseTiming();
      add_window();
      robot.SetState(q, v);
      steps = 0;
      bench.ResumeTiming();
    }
  }
  add_window();
  Describe(robot, bench);
  bench.counters["rejected_steps"] = static_cast<double>(total.rejected_steps);
  // what a step costs in the solver's units: its Newton iterations (one solve each, after the
  // first) and factorizations (substeps of stiff elements show here)
  const double steps_taken = std::max<double>(1.0, static_cast<double>(total.steps));
  bench.counters["newton_per_step"] = static_cast<double>(total.newton_iterations) / steps_taken;
  bench.counters["factorizations_per_step"] =
      static_cast<double>(total.numeric_factorizations) / steps_taken;
}

const bool registered = [] {
  for (const RobotCase& c : FindRobots()) {
    benchmark::RegisterBenchmark(("Robot/ForwardDynamics/" + c.name).c_str(),
                                 BM_RobotForwardDynamics, c);
    RegisterMuJoCoForwardDynamics(c);
    benchmark::RegisterBenchmark(("Robot/Step/" + c.name).c_str(), BM_RobotStep, c);
    RegisterMuJoCoStep(c);
  }
  return true;
}();

}  // namespace
}  // namespace orthodyn::bench
