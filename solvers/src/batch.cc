#include "orthodyn/solvers/batch.h"

#include <fmt/format.h>
#include <time.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <system_error>
#include <thread>

#include "orthodyn/core/model.h"

namespace orthodyn {
namespace {

constexpr double kMaxStepsPerRun = 1e12;

double ProcessCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

std::string What(const std::exception_ptr& error) {
  try {
    std::rethrow_exception(error);
  } catch (const std::exception& e) {
    return e.what();
  } catch (...) {
    return "an exception that is not a std::exception";
  }
}

// `steps` steps of h, the last one `last_step` long (the rule of `orthodyn simulate`).
struct StepPlan {
  std::int64_t steps = 0;
  double last_step = 0.0;
};

StepPlan PlanSteps(double duration, double h) {
  if (!std::isfinite(duration) || duration <= 0.0) {
    throw std::invalid_argument(
        fmt::format("RunBatch(): duration must be positive and finite, got {}", duration));
  }
  if (!std::isfinite(h) || h <= 0.0) {
    throw std::invalid_argument(
        fmt::format("RunBatch(): step h must be positive and finite, got {}", h));
  }
  if (h > duration) {
    throw std::invalid_argument(
        fmt::format("RunBatch(): step h = {} is longer than the duration {}", h, duration));
  }
  const double ratio = duration / h;
  if (ratio > kMaxStepsPerRun) {
    throw std::invalid_argument(
        fmt::format("RunBatch(): duration {} / h {} is {:.3g} steps per run, more than {:.0e}",
                    duration, h, ratio, kMaxStepsPerRun));
  }
  StepPlan plan;
  const double nearest = std::round(ratio);
  if (std::abs(ratio - nearest) <= 1e-9 * nearest) {
    plan.steps = static_cast<std::int64_t>(nearest);
    plan.last_step = h;
  } else {
    plan.steps = static_cast<std::int64_t>(std::ceil(ratio));
    plan.last_step = duration - static_cast<double>(plan.steps - 1) * h;
  }
  return plan;
}

}  // namespace

int BatchThreadCount(int num_runs, int num_threads) {
  int threads = num_threads;
  if (threads == 0) threads = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  return std::max(0, std::min(threads, num_runs));
}

std::vector<std::exception_ptr> ForEachRun(
    int num_runs, int num_threads, const std::function<BatchRunFunction(int worker)>& make_worker) {
  if (num_runs < 0) {
    throw std::invalid_argument(
        fmt::format("ForEachRun(): the number of runs must not be negative, got {}", num_runs));
  }
  if (num_threads < 0) {
    throw std::invalid_argument(
        fmt::format("ForEachRun(): the number of threads must not be negative (0: the hardware's "
                    "concurrency), got {}",
                    num_threads));
  }
  std::vector<std::exception_ptr> errors(static_cast<size_t>(num_runs));
  const int threads = BatchThreadCount(num_runs, num_threads);
  if (threads == 0) return errors;

  // Each run writes only its own entry of `errors`, and join() orders those writes before the
  // reads below; the counter is the only thing the workers share while they run.
  // 64 bits: every worker increments once past the last run, which must not wrap at INT_MAX
  std::atomic<std::int64_t> next_run{0};
  std::vector<std::exception_ptr> setup_errors(static_cast<size_t>(threads));
  auto work = [&](int worker) {
    BatchRunFunction run;
    try {
      run = make_worker(worker);
    } catch (...) {
      setup_errors[static_cast<size_t>(worker)] = std::current_exception();
      return;
    }
    for (;;) {
      const std::int64_t next = next_run.fetch_add(1, std::memory_order_relaxed);
      if (next >= num_runs) return;
      const int i = static_cast<int>(next);
      try {
        run(i);
      } catch (...) {
        errors[static_cast<size_t>(i)] = std::current_exception();
      }
    }
  };

  std::vector<std::thread> pool;
  pool.reserve(static_cast<size_t>(threads - 1));
  std::optional<std::system_error> start_failure;
  try {
    for (int w = 1; w < threads; ++w) pool.emplace_back(work, w);
  } catch (const std::system_error& e) {
    // fewer threads than asked for: the ones started (and this one) take every run
    start_failure = e;
  }
  work(0);
  for (std::thread& t : pool) t.join();

  // Runs no worker took: every worker that started failed to set up.
  const int taken = static_cast<int>(std::min<std::int64_t>(next_run.load(), num_runs));
  if (taken < num_runs) {
    std::exception_ptr cause;
    for (const std::exception_ptr& e : setup_errors) {
      if (e) {
        cause = e;
        break;
      }
    }
    if (!cause && start_failure) cause = std::make_exception_ptr(*start_failure);
    for (int i = taken; i < num_runs; ++i) errors[static_cast<size_t>(i)] = cause;
  }
  return errors;
}

int BatchResult::num_failed() const {
  return static_cast<int>(
      std::count_if(runs.begin(), runs.end(), [](const BatchRun& r) { return !r.ok(); }));
}

BatchResult RunBatch(const Model& model, int num_runs,
                     const std::function<State(int run)>& initial_state,
                     const BatchOptions& options) {
  if (num_runs < 0) {
    throw std::invalid_argument(
        fmt::format("RunBatch(): the number of runs must not be negative, got {}", num_runs));
  }
  if (options.num_threads < 0) {
    throw std::invalid_argument(fmt::format(
        "RunBatch(): num_threads must not be negative (0: the hardware's concurrency), got {}",
        options.num_threads));
  }
  const StepPlan plan = PlanSteps(options.duration, options.h);

  BatchResult result;
  result.runs.resize(static_cast<size_t>(num_runs));
  result.num_threads = BatchThreadCount(num_runs, options.num_threads);
  const double cpu0 = ProcessCpuSeconds();
  const auto wall0 = std::chrono::steady_clock::now();

  const std::vector<std::exception_ptr> errors =
      ForEachRun(num_runs, options.num_threads, [&](int /*worker*/) -> BatchRunFunction {
        // Made on its own thread, so that its buffers come from that thread's malloc arena and
        // share no cache line with another worker's.
        auto rattle = std::make_shared<Rattle>(model, options.rattle, options.workspace);
        return [&, rattle](int i) {
          // The run steps a State of its own thread and hands it over at the end: the State in
          // result.runs sits next to other runs' (other threads'), and a step writes its t and
          // swaps its x, which would share cache lines between the threads on every step.
          BatchRun& out = result.runs[static_cast<size_t>(i)];
          State state = initial_state(i);
          std::int64_t steps = 0;
          rattle->Restart();
          try {
            for (std::int64_t n = 1; n <= plan.steps; ++n) {
              rattle->Step(&state, n == plan.steps ? plan.last_step : options.h);
              steps = n;
            }
          } catch (...) {
            out.state = std::move(state);
            out.steps = steps;
            out.stats = rattle->stats();
            throw;
          }
          out.state = std::move(state);
          out.steps = steps;
          out.stats = rattle->stats();
        };
      });

  for (size_t i = 0; i < errors.size(); ++i) {
    if (!errors[i]) continue;
    BatchRun& run = result.runs[i];
    run.error = errors[i];
    run.message = What(errors[i]);
  }
  result.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  result.cpu_seconds = ProcessCpuSeconds() - cpu0;
  return result;
}

BatchResult RunBatch(const Model& model, const std::vector<State>& initial_states,
                     const BatchOptions& options) {
  return RunBatch(
      model, static_cast<int>(initial_states.size()),
      [&initial_states](int i) { return initial_states[static_cast<size_t>(i)]; }, options);
}

}  // namespace orthodyn
