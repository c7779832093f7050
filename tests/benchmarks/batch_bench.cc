// Batch/Rattle/<threads>: 8 RATTLE runs of the bundled six-joint arm, 0.2 s at 1 ms each, on 1 or
// 2 threads (solvers/batch.h), the Model shared. `speedup` is the real time of the 1-thread batch
// over this one's; on a machine with at least 2 free cores it should be close to 2, since the runs
// share nothing but the Model, which they only read.
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "orthodyn/io/robot.h"
#include "orthodyn/solvers/batch.h"

namespace orthodyn {
namespace {

constexpr int kBatchRuns = 8;
constexpr double kBatchDuration = 0.2, kBatchStep = 1e-3;

// Real seconds per batch on one thread, once Batch/Rattle/1 has run: the mean and the fastest.
double serial_batch_seconds = 0.0, serial_batch_best = 0.0;

// Run i starts from q = 0.3 (1, −1, 1, …) + 0.01 i at rest, so the runs differ.
std::vector<State> BatchInitialStates(Robot* robot) {
  std::vector<State> states;
  for (int i = 0; i < kBatchRuns; ++i) {
    Eigen::VectorXd q(robot->num_positions());
    for (int k = 0; k < q.size(); ++k) q(k) = (k % 2 == 0 ? 0.3 : -0.3) + 0.01 * i;
    robot->SetState(q, Eigen::VectorXd::Zero(robot->num_velocities()));
    states.push_back(robot->state());
  }
  return states;
}

// Real seconds of one batch; adds the process's CPU seconds over it to *cpu_seconds.
double TimeBatch(const Model& model, const std::vector<State>& states, const BatchOptions& options,
                 double* cpu_seconds = nullptr) {
  const auto start = std::chrono::steady_clock::now();
  const BatchResult batch = RunBatch(model, states, options);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (batch.num_failed() > 0) throw std::runtime_error("Batch/Rattle: a run failed");
  benchmark::DoNotOptimize(batch.runs.back().state.x.data());
  if (cpu_seconds != nullptr) *cpu_seconds += batch.cpu_seconds;
  return seconds;
}

void BM_BatchRattle(benchmark::State& bench) {
  Robot robot = Robot::FromUrdfFile(std::filesystem::path(ORTHODYN_BUNDLED_ROBOTS_DIR) /
                                    "orthodyn_arm6.urdf");
  const std::vector<State> states = BatchInitialStates(&robot);
  BatchOptions options;
  options.duration = kBatchDuration;
  options.h = kBatchStep;
  options.num_threads = static_cast<int>(bench.range(0));
  double total = 0.0, cpu = 0.0, best = HUGE_VAL;
  for (auto _ : bench) {
    const double seconds = TimeBatch(robot.model(), states, options, &cpu);
    total += seconds;
    best = std::min(best, seconds);
  }
  const double per_batch = total / static_cast<double>(bench.iterations());
  if (options.num_threads == 1) {
    serial_batch_seconds = per_batch;
    serial_batch_best = best;
  }
  if (serial_batch_seconds == 0.0) {
    // run alone (a filter left out Batch/Rattle/1): measure the serial batch here, untimed
    BatchOptions serial = options;
    serial.num_threads = 1;
    double fastest = HUGE_VAL;
    for (int k = 0; k < 5; ++k) {
      fastest = std::min(fastest, TimeBatch(robot.model(), states, serial));
    }
    serial_batch_seconds = serial_batch_best = fastest;
  }
  bench.counters["speedup"] = serial_batch_seconds / per_batch;
  // The fastest batches: on a machine shared with other work, the ones it disturbed least.
  bench.counters["speedup_best"] = serial_batch_best / best;
  // CPU seconds per real second: about `threads` when every thread had a core of its own; less
  // means the threads waited (another process on the cores, a lock)
  bench.counters["cpu_per_real"] = cpu / total;
  bench.counters["threads"] = BatchThreadCount(kBatchRuns, options.num_threads);
  // simulated seconds per real second, all runs together
  bench.counters["sim_per_real"] = kBatchRuns * kBatchDuration / per_batch;
}
BENCHMARK(BM_BatchRattle)
    ->Name("Batch/Rattle")
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace orthodyn
