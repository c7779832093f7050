#include "simulate_batch.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <climits>
#include <cmath>
#include <exception>
#include <iostream>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "command_simulate.h"
#include "cpu_time.h"
#include "exit_status.h"
#include "orthodyn/core/error.h"
#include "orthodyn/solvers/batch.h"

namespace orthodyn::cli {
namespace {

// At most this many failed runs are listed one per line; the rest are counted.
constexpr int kListedFailures = 10;

// SplitMix64 (Steele, Lea, Flood 2014): defined bit for bit, unlike std::uniform_real_distribution,
// whose algorithm each standard library chooses.
std::uint64_t NextSplitMix64(std::uint64_t* state) {
  std::uint64_t z = (*state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// Uniform in [−1, 1): the top 53 bits as a fraction, exactly representable.
double NextUniform(std::uint64_t* state) {
  return 2.0 * static_cast<double>(NextSplitMix64(state) >> 11) * 0x1.0p-53 - 1.0;
}

int StatusOf(const std::exception_ptr& error, std::string* message) {
  try {
    std::rethrow_exception(error);
  } catch (const NumericalError& e) {
    *message = e.what();
    return kExitNumericalFailure;
  } catch (const std::invalid_argument& e) {
    *message = e.what();
    return kExitBadInput;
  } catch (const std::exception& e) {
    *message = e.what();
  } catch (...) {
    *message = "an exception that is not a std::exception";
  }
  return kExitFailure;
}

void PrintBatchSummary(const SimulateArguments& args, const std::string& robot_name,
                       bool floating_base, const std::vector<std::string>& names,
                       const StepPlan& plan, const BatchOutcome& batch) {
  const std::vector<BatchRunOutcome>& runs = batch.runs;
  const int threads = batch.threads;
  std::string out;
  auto line = [&out](const std::string& text) { out += text + "\n"; };
  line(fmt::format("robot: {} ({})", robot_name, args.robot.file));
  line(fmt::format("integrator: {}", args.integrator));
  line(fmt::format("base: {}", floating_base ? "floating" : "fixed"));
  if (plan.last_step == args.dt) {
    line(fmt::format("dt: {:.6g} s", args.dt));
  } else {
    line(fmt::format("dt: {:.6g} s (last step {:.6g} s)", args.dt, plan.last_step));
  }
  line(fmt::format(
      "batch: {} runs on {} thread{}, q0 perturbed by up to ±{:g} per coordinate (run 0 as given)",
      runs.size(), threads, threads == 1 ? "" : "s", kBatchPerturbation));

  std::vector<size_t> failed;
  for (size_t i = 0; i < runs.size(); ++i) {
    if (runs[i].status != kExitOk) failed.push_back(i);
  }
  line(failed.empty() ? std::string("status: ok")
                      : fmt::format("status: {} of {} runs failed", failed.size(), runs.size()));
  for (size_t k = 0; k < failed.size() && k < static_cast<size_t>(kListedFailures); ++k) {
    line(fmt::format("failed run {}: {}", failed[k], OneLine(runs[failed[k]].message)));
  }
  if (failed.size() > static_cast<size_t>(kListedFailures)) {
    line(fmt::format("failed runs not listed: {}", failed.size() - kListedFailures));
  }

  // Sums in run order and maxima: the same numbers for every thread count.
  std::int64_t steps = 0, rejected = 0;
  double simulated = 0.0, max_position = 0.0, max_velocity = 0.0, max_drift = 0.0;
  for (const BatchRunOutcome& r : runs) {
    steps += r.steps;
    rejected += r.stats.rejected_steps;
    simulated += r.t;
    max_position = std::max(max_position, r.stats.max_position_residual);
    max_velocity = std::max(max_velocity, r.stats.max_velocity_residual);
    max_drift = std::max(max_drift, r.energy.max_drift);
  }
  line(fmt::format("steps: {} (all runs)", steps));
  line(fmt::format("simulated time: {:.6g} s (all runs)", simulated));
  line(fmt::format("cpu time: {:.6g} s", batch.cpu));
  line(fmt::format("wall time: {:.6g} s", batch.wall));
  line(fmt::format("simulated time per wall second: {:.4g} (all runs)",
                   batch.wall > 0.0 ? simulated / batch.wall : HUGE_VAL));
  line(fmt::format("max position residual: {:.3g}", max_position));
  line(fmt::format("max velocity residual: {:.3g}", max_velocity));
  line(fmt::format("max energy drift: {:.3g} J", max_drift));
  line(fmt::format("rejected steps: {} (all runs)", rejected));

  const size_t finished = runs.size() - failed.size();
  if (finished > 0) {
    line(fmt::format("final q over the {} finished run{} (min .. max, spread):", finished,
                     finished == 1 ? "" : "s"));
    for (size_t k = 0; k < names.size(); ++k) {
      double lo = HUGE_VAL, hi = -HUGE_VAL;
      for (const BatchRunOutcome& r : runs) {
        if (r.status != kExitOk) continue;
        lo = std::min(lo, r.q(static_cast<Eigen::Index>(k)));
        hi = std::max(hi, r.q(static_cast<Eigen::Index>(k)));
      }
      line(fmt::format("  {}: {:.6g} .. {:.6g}, {:.3g}", names[k], lo, hi, hi - lo));
    }
  }
  std::cout << out << std::flush;
}

}  // namespace

int ParseCount(std::string_view text, std::string_view flag, std::string_view what) {
  const bool digits = !text.empty() && std::all_of(text.begin(), text.end(),
                                                   [](char c) { return c >= '0' && c <= '9'; });
  if (!digits) {
    throw BadInput(
        fmt::format("{}: expected a positive whole number ({}), got '{}'", flag, what, text));
  }
  long long value = 0;
  for (const char c : text) {
    value = 10 * value + (c - '0');
    if (value > INT_MAX) {
      throw BadInput(
          fmt::format("{}: too large ({}), got '{}'; at most {}", flag, what, text, INT_MAX));
    }
  }
  if (value == 0) {
    throw BadInput(fmt::format("{}: must be at least 1 ({}), got '{}'", flag, what, text));
  }
  return static_cast<int>(value);
}

Eigen::VectorXd PerturbedPositions(const Eigen::VectorXd& q0, int run) {
  if (run == 0) return q0;
  std::uint64_t state = static_cast<std::uint64_t>(run);
  Eigen::VectorXd q = q0;
  for (Eigen::Index k = 0; k < q.size(); ++k) q(k) += kBatchPerturbation * NextUniform(&state);
  return q;
}

BatchOutcome SimulateBatch(const SimulateArguments& args, const StepPlan& plan,
                           const BaseState& base, Robot robot, const Eigen::VectorXd& q0,
                           const Eigen::VectorXd& v0, int runs, int threads) {
  const auto first = std::make_shared<Robot>(std::move(robot));
  BatchOutcome batch;
  batch.runs.resize(static_cast<size_t>(runs));
  batch.threads = BatchThreadCount(runs, threads);

  const double cpu0 = ProcessCpuSeconds();
  const auto wall0 = std::chrono::steady_clock::now();
  const std::vector<std::exception_ptr> errors =
      ForEachRun(runs, threads, [&](int worker) -> BatchRunFunction {
        // A Robot is not thread-safe (its queries fill caches): each worker has its own, loaded
        // on its own thread so that its buffers come from that thread's malloc arena.
        const std::shared_ptr<Robot> r =
            worker == 0
                ? first
                : std::make_shared<Robot>(LoadRobot(args.robot, SimulateRobotOptions(args)));
        return [&, r](int i) {
          // Filled here and moved into place at the end, so that the threads do not write to
          // neighbouring entries of batch.runs while they step.
          BatchRunOutcome outcome;
          try {
            SetInitialState(args.robot, PerturbedPositions(q0, i), v0, base, r.get());
            for (std::int64_t n = 1; n <= plan.steps; ++n) {
              r->Step(n == plan.steps ? plan.last_step : args.dt);
              outcome.steps = n;
            }
          } catch (...) {
            outcome.status = StatusOf(std::current_exception(), &outcome.message);
          }
          outcome.t = r->time();
          outcome.q = r->q();
          outcome.stats = r->stats();
          outcome.energy = r->energy();
          batch.runs[static_cast<size_t>(i)] = std::move(outcome);
        };
      });
  batch.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  batch.cpu = ProcessCpuSeconds() - cpu0;
  // What escaped a run: no worker could load its robot.
  for (size_t i = 0; i < errors.size(); ++i) {
    if (errors[i]) batch.runs[i].status = StatusOf(errors[i], &batch.runs[i].message);
  }
  return batch;
}

int RunSimulateBatch(const SimulateArguments& args, const StepPlan& plan, const BaseState& base,
                     Robot robot, const Eigen::VectorXd& q0, const Eigen::VectorXd& v0, int runs,
                     int threads) {
  // the summary's names and base come from a robot of its own: `robot` goes to worker 0
  const std::vector<std::string> names = CoordinateNames(robot);
  const std::string robot_name = robot.info().robot_name;
  const bool floating = robot.floating_base();
  const BatchOutcome batch =
      SimulateBatch(args, plan, base, std::move(robot), q0, v0, runs, threads);
  PrintBatchSummary(args, robot_name, floating, names, plan, batch);

  int failed = 0, status = kExitOk, first_failed = -1;
  for (size_t i = 0; i < batch.runs.size(); ++i) {
    const BatchRunOutcome& r = batch.runs[i];
    if (r.status == kExitOk) continue;
    ++failed;
    if (first_failed < 0) first_failed = static_cast<int>(i);
    // a failure that is not numerical is the more serious finding: it decides the status
    if (status == kExitOk || status == kExitNumericalFailure) status = r.status;
  }
  if (first_failed >= 0) {
    PrintError(fmt::format("{}: {} of {} runs failed; run {}: {}", args.robot.file, failed, runs,
                           first_failed, batch.runs[static_cast<size_t>(first_failed)].message));
  }
  return status;
}

}  // namespace orthodyn::cli
