#include "command_simulate.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <utility>
#include <vector>

#include "cpu_time.h"
#include "exit_status.h"
#include "number_list.h"
#include "orthodyn/core/error.h"
#include "orthodyn/io/scene.h"
#include "progress_bar.h"
#include "scene_simulate.h"
#include "simulate_batch.h"
#include "step_statistics.h"
#include "trajectory_csv.h"

namespace orthodyn::cli {
namespace {

const std::vector<std::string> kIntegrators = IntegratorNames();

constexpr double kMaxSteps = 1e12;

std::string JoinNames(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

void CheckIntegrator(const SimulateArguments& args) {
  for (const std::string& name : kIntegrators) {
    if (args.integrator == name) return;
  }
  throw BadInput(fmt::format("--integrator: unknown integrator '{}'; available: {}",
                             args.integrator, JoinNames(kIntegrators)));
}

struct RunTimes {
  double cpu = 0.0, wall = 0.0;
};

void PrintSummary(const SimulateArguments& args, const Robot& robot, const StepPlan& plan,
                  std::int64_t steps_taken, const RunTimes& times, const std::string& status) {
  const IntegratorStats& stats = robot.stats();
  const EnergyBalance& energy = robot.energy();
  std::string out;
  auto line = [&out](const std::string& text) { out += text + "\n"; };
  line(fmt::format("robot: {} ({})", robot.info().robot_name, args.robot.file));
  line(fmt::format("integrator: {}{}", args.integrator,
                   args.rtol > 0.0
                       ? fmt::format(" (error control: rtol {:g}, atol {:g})", args.rtol, args.atol)
                       : std::string()));
  line(fmt::format("base: {}", robot.floating_base() ? "floating" : "fixed"));
  if (plan.last_step == args.dt) {
    line(fmt::format("dt: {:.6g} s", args.dt));
  } else {
    line(fmt::format("dt: {:.6g} s (last step {:.6g} s)", args.dt, plan.last_step));
  }
  line(fmt::format("status: {}", status));
  line(fmt::format("steps: {}", steps_taken));
  line(fmt::format("simulated time: {:.6g} s", robot.time()));
  line(fmt::format("cpu time: {:.6g} s", times.cpu));
  line(fmt::format("wall time: {:.6g} s", times.wall));
  line(fmt::format("real-time factor: {:.4g}",
                   times.wall > 0.0 ? robot.time() / times.wall : HUGE_VAL));
  line(fmt::format("max position residual: {:.3g}", stats.max_position_residual));
  line(fmt::format("max velocity residual: {:.3g}", stats.max_velocity_residual));
  const double scale = std::abs(energy.initial) + std::abs(energy.work);
  std::string drift = fmt::format("energy drift: {:.3g} J", energy.max_drift);
  if (scale > 0.0) {
    drift +=
        fmt::format(" ({:.3g} relative to |E0| + |W| = {:.6g} J)", energy.max_drift / scale, scale);
  }
  if (!energy.conservative) drift += " (energy balance including damper work)";
  line(drift);
  line(fmt::format("initial energy: {:.9g} J", energy.initial));
  line(fmt::format("non-conservative work: {:.9g} J", energy.work));
  AppendStepStatistics(stats, &out);
  if (!args.out.empty()) line(fmt::format("trajectory: {}", args.out));
  std::cout << out << std::flush;
}

}  // namespace

StepPlan PlanSteps(double duration, double dt) {
  if (!std::isfinite(duration) || duration <= 0.0) {
    throw BadInput(fmt::format("--duration: must be positive and finite, got {}", duration));
  }
  if (!std::isfinite(dt) || dt <= 0.0) {
    throw BadInput(fmt::format("--dt: must be positive and finite, got {}", dt));
  }
  if (dt > duration) {
    throw BadInput(fmt::format("--dt: {} is longer than --duration {}", dt, duration));
  }
  const double ratio = duration / dt;
  if (ratio > kMaxSteps) {
    throw BadInput(fmt::format("--duration {} / --dt {} is {:.3g} steps, more than {:.0e}",
                               duration, dt, ratio, kMaxSteps));
  }
  StepPlan plan;
  const double nearest = std::round(ratio);
  if (std::abs(ratio - nearest) <= 1e-9 * nearest) {
    plan.steps = static_cast<std::int64_t>(nearest);
    plan.last_step = dt;
  } else {
    plan.steps = static_cast<std::int64_t>(std::ceil(ratio));
    plan.last_step = duration - static_cast<double>(plan.steps - 1) * dt;
  }
  return plan;
}

RobotOptions SimulateRobotOptions(const SimulateArguments& args) {
  RobotOptions options;
  options.integrator = args.integrator;
  options.step.rtol = args.rtol;
  options.step.atol = args.atol;
  options.step.h_min = args.h_min;
  return options;
}

CLI::App* AddSimulateCommand(CLI::App* app, SimulateArguments* args) {
  CLI::App* command = app->add_subcommand(
      "simulate",
      "simulate the robot without efforts (gravity, joint dampers) and print a summary");
  AddRobotArguments(command, &args->robot, /*base_state=*/true);
  args->duration_option =
      command->add_option("--duration", args->duration, "simulated time in seconds (default 1)");
  args->dt_option = command->add_option("--dt", args->dt, "step size in seconds (default 1e-3)");
  args->integrator_option = command->add_option(
      "--integrator", args->integrator,
      "integrator; available: " + JoinNames(kIntegrators) + " (default rattle)");
  args->rtol_option =
      command->add_option("--rtol", args->rtol,
                          "relative tolerance of error control (step doubling); 0, the default, "
                          "takes steps of --dt");
  args->atol_option = command->add_option("--atol", args->atol,
                                          "absolute tolerance of error control (default 1e-8)");
  args->h_min_option =
      command->add_option("--h-min", args->h_min,
                          "smallest step before a failing run ends with an error (default: --dt "
                          "halved 6 times; with --rtol, round-off of t)");
  args->q0_option =
      command->add_option("--q0", args->q0,
                          "initial joint positions in URDF order (movable joints, mimic followers "
                          "excluded), separated by spaces or commas; default 0");
  args->v0_option =
      command->add_option("--v0", args->v0, "initial joint velocities, same order; default 0");
  command->add_option("--out", args->out,
                      "write the trajectory as CSV: t,q.<joint>...,v.<joint>... (and base.* "
                      "columns with a floating base), one row per step plus t = 0, %.17g");
  args->batch_option = command->add_option(
      "--batch", args->batch,
      fmt::format("N simulations, run i from q0 perturbed by a fixed pseudo-random amount in "
                  "±{:g} per coordinate seeded by i (run 0 as given), and a batch summary; "
                  "default 1, the plain run. Not with --out",
                  kBatchPerturbation));
  args->threads_option = command->add_option(
      "--threads", args->threads,
      "threads for --batch, one robot each (default: the hardware's concurrency; never more "
      "than N); the results do not depend on it");
  return command;
}

int RunSimulate(const SimulateArguments& args) {
  // a scene is told from a URDF by its root element, not by its extension
  if (IsSceneFile(args.robot.file)) return RunSceneSimulate(args);
  // everything that can be wrong with the input is found before --out is opened
  CheckIntegrator(args);
  const StepPlan plan = PlanSteps(args.duration, args.dt);
  auto nonnegative = [](double value, const char* flag) {
    if (!(value >= 0.0) || !std::isfinite(value)) {
      throw BadInput(fmt::format("{}: must be finite and >= 0, got {}", flag, value));
    }
  };
  nonnegative(args.rtol, "--rtol");
  nonnegative(args.atol, "--atol");
  nonnegative(args.h_min, "--h-min");
  if (args.rtol > 0.0 && args.atol <= 0.0) {
    throw BadInput("--atol: must be positive with --rtol (coordinates that pass through 0)");
  }
  const int runs = args.batch_option && args.batch_option->count() > 0
                       ? ParseCount(args.batch, "--batch", "runs")
                       : 1;
  const int threads = args.threads_option && args.threads_option->count() > 0
                          ? ParseCount(args.threads, "--threads", "threads")
                          : 0;  // the hardware's concurrency
  if (runs > 1 && !args.out.empty()) {
    throw BadInput(fmt::format(
        "--out: not with --batch {} (one trajectory for many runs); write run 0's trajectory "
        "with --batch 1, the plain run",
        runs));
  }
  const BaseState base = ParseBaseState(args.robot);
  Robot robot = LoadRobot(args.robot, SimulateRobotOptions(args));
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(robot.num_positions());
  Eigen::VectorXd v0 = Eigen::VectorXd::Zero(robot.num_velocities());
  if (args.q0_option && args.q0_option->count() > 0) {
    q0 = ParseNumberVector(args.q0, FlagLabel(args.robot, "--q0"), robot.num_positions(),
                           "joint positions in URDF order, mimic followers excluded");
  }
  if (args.v0_option && args.v0_option->count() > 0) {
    v0 = ParseNumberVector(args.v0, FlagLabel(args.robot, "--v0"), robot.num_velocities(),
                           "joint velocities in URDF order, mimic followers excluded");
  }
  SetInitialState(args.robot, q0, v0, base, &robot);
  if (runs > 1) {
    return RunSimulateBatch(args, plan, base, std::move(robot), q0, v0, runs, threads);
  }

  std::unique_ptr<TrajectoryCsv> csv;
  if (!args.out.empty()) {
    csv = std::make_unique<TrajectoryCsv>(args.out, robot);
    csv->WriteRow(robot);
  }

  ProgressBar progress(args.duration);
  const double cpu0 = ProcessCpuSeconds();
  const auto wall0 = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    RunTimes t;
    t.cpu = ProcessCpuSeconds() - cpu0;
    t.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    return t;
  };
  double last_row_time = robot.time();
  std::int64_t steps_taken = 0;
  try {
    for (std::int64_t n = 1; n <= plan.steps; ++n) {
      robot.Step(n == plan.steps ? plan.last_step : args.dt);
      ++steps_taken;
      if (csv) {
        csv->WriteRow(robot);
        last_row_time = robot.time();
      }
      progress.Update(robot.time());
    }
  } catch (const std::invalid_argument&) {
    // bad input found only by the first step: leave nothing at --out, as for all bad input
    progress.Clear();
    if (csv) {
      csv.reset();
      std::remove(args.out.c_str());
    }
    throw;
  } catch (const NumericalError& e) {
    const RunTimes times = elapsed();
    progress.Clear();
    std::string kept;
    if (csv) {
      const std::int64_t rows = csv->rows();
      csv->Close();
      kept = fmt::format("; {} keeps the {} row{} written (up to t = {:.6g} s)", args.out, rows,
                         rows == 1 ? "" : "s", last_row_time);
    }
    PrintError(fmt::format("{}: {}{}", args.robot.file, e.what(), kept));
    PrintSummary(args, robot, plan, steps_taken, times,
                 fmt::format("numerical failure at t = {:.6g} s", e.time()));
    return kExitNumericalFailure;
  }
  const RunTimes times = elapsed();
  progress.Clear();
  if (csv) csv->Close();
  PrintSummary(args, robot, plan, steps_taken, times, "ok");
  return kExitOk;
}

}  // namespace orthodyn::cli
