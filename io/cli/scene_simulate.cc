#include "scene_simulate.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

#include "cpu_time.h"
#include "exit_status.h"
#include "orthodyn/core/error.h"
#include "orthodyn/io/scene.h"
#include "orthodyn/joints/registry.h"
#include "orthodyn/solvers/redundant_rows.h"
#include "progress_bar.h"
#include "scene_csv.h"
#include "step_statistics.h"

namespace orthodyn::cli {
namespace {

bool Given(const CLI::Option* option) { return option != nullptr && option->count() > 0; }

// What the run uses: the scene's settings, each overridden by its flag when given.
struct SceneRun {
  std::string integrator;
  double dt = 0.0, duration = 0.0;
  IntegratorOptions options;
  double rho_infinity = 0.9;
};

SceneRun Settings(const SimulateArguments& args, const Scene& scene) {
  SceneRun run;
  run.integrator = Given(args.integrator_option) ? args.integrator : scene.integrator.name;
  run.dt = Given(args.dt_option) ? args.dt : scene.integrator.h;
  run.duration = Given(args.duration_option) ? args.duration : scene.duration;
  run.options = scene.integrator.options;
  if (Given(args.rtol_option)) run.options.rtol = args.rtol;
  if (Given(args.atol_option)) run.options.atol = args.atol;
  if (Given(args.h_min_option)) run.options.h_min = args.h_min;
  run.rho_infinity = scene.integrator.rho_infinity;
  bool known = false;
  std::string names;
  for (const std::string& n : IntegratorNames()) {
    known = known || n == run.integrator;
    names += (names.empty() ? "" : ", ") + n;
  }
  if (!known) {
    throw BadInput(
        fmt::format("--integrator: unknown integrator '{}'; available: {}", run.integrator, names));
  }
  for (const auto& [value, flag] :
       {std::pair{run.options.rtol, "--rtol"}, std::pair{run.options.atol, "--atol"},
        std::pair{run.options.h_min, "--h-min"}}) {
    if (!(value >= 0.0) || !std::isfinite(value)) {
      throw BadInput(fmt::format("{}: must be finite and >= 0, got {}", flag, value));
    }
  }
  if (run.options.rtol > 0.0 && run.options.atol <= 0.0) {
    throw BadInput("--atol: must be positive with --rtol (coordinates that pass through 0)");
  }
  return run;
}

// The integrator with the energy tracked (the summary reports it) and the scene's ρ∞.
std::unique_ptr<Integrator> MakeRunIntegrator(const SceneRun& run, const Model& model) {
  SceneIntegrator settings;
  settings.name = run.integrator;
  settings.h = run.dt;
  settings.options = run.options;
  settings.rho_infinity = run.rho_infinity;
  return MakeSceneIntegrator(model, settings, /*track_energy=*/true);
}

void RefuseUrdfFlags(const SimulateArguments& args) {
  const RobotArguments& robot = args.robot;
  const std::pair<bool, const char*> flags[] = {{robot.floating_base, "--floating-base"},
                                                {Given(args.q0_option), "--q0"},
                                                {Given(args.v0_option), "--v0"},
                                                {robot.base_pose_given(), "--base-pose"},
                                                {robot.base_twist_given(), "--base-twist"},
                                                {Given(args.batch_option), "--batch"},
                                                {Given(args.threads_option), "--threads"}};
  for (const auto& [given, flag] : flags) {
    if (!given) continue;
    throw BadInput(fmt::format(
        "{}: {}: not with a scene file (its <include floating_base> and <state> say what the "
        "URDF flags would)",
        robot.file, flag));
  }
}

struct RunTimes {
  double cpu = 0.0, wall = 0.0;
};

void PrintSummary(const SimulateArguments& args, const Scene& scene, const SceneRun& run,
                  const StepPlan& plan, const Integrator& integrator, const State& state,
                  std::int64_t steps_taken, const RunTimes& times, const std::string& status,
                  const std::string& redundancy) {
  const IntegratorStats& stats = integrator.stats();
  std::string out;
  auto line = [&out](const std::string& text) { out += text + "\n"; };
  line(fmt::format("scene: {} ({})", scene.name.empty() ? "(unnamed)" : scene.name,
                   args.robot.file));
  line(fmt::format("bodies: {}, joints: {}, force elements: {}", scene.model.num_bodies(),
                   scene.model.num_joints(), scene.model.force_elements().size()));
  std::string integrator_line = fmt::format("integrator: {}", run.integrator);
  if (run.integrator == "generalized-alpha") {
    integrator_line += fmt::format(" (rho_infinity {:g})", run.rho_infinity);
  }
  if (run.options.rtol > 0.0) {
    integrator_line +=
        fmt::format(" (error control: rtol {:g}, atol {:g})", run.options.rtol, run.options.atol);
  }
  line(integrator_line);
  if (!redundancy.empty()) line("redundant rows: " + redundancy);
  if (plan.last_step == run.dt) {
    line(fmt::format("dt: {:.6g} s", run.dt));
  } else {
    line(fmt::format("dt: {:.6g} s (last step {:.6g} s)", run.dt, plan.last_step));
  }
  line(fmt::format("status: {}", status));
  line(fmt::format("steps: {}", steps_taken));
  line(fmt::format("simulated time: {:.6g} s", state.t));
  line(fmt::format("cpu time: {:.6g} s", times.cpu));
  line(fmt::format("wall time: {:.6g} s", times.wall));
  line(fmt::format("real-time factor: {:.4g}", times.wall > 0.0 ? state.t / times.wall : HUGE_VAL));
  line(fmt::format("max position residual: {:.3g}", stats.max_position_residual));
  line(fmt::format("max velocity residual: {:.3g}", stats.max_velocity_residual));
  if (stats.energy_defined) {
    line(fmt::format("energy drift: {:.3g} J (initial energy {:.9g} J)", stats.max_energy_error,
                     stats.initial_energy));
  } else {
    line("energy drift: not tracked (a force element is not conservative)");
  }
  AppendStepStatistics(stats, &out);
  if (!args.out.empty()) line(fmt::format("trajectory: {}", args.out));
  std::cout << out << std::flush;
}

}  // namespace

int RunSceneSimulate(const SimulateArguments& args) {
  RefuseUrdfFlags(args);
  JointRegistry registry = JointRegistry::WithBuiltins();
  Scene scene = LoadSceneFile(args.robot.file, registry);
  const SceneRun run = Settings(args, scene);
  const StepPlan plan = PlanSteps(run.duration, run.dt);
  std::unique_ptr<Integrator> integrator = MakeRunIntegrator(run, scene.model);
  State& state = scene.state;
  // Reported once, at set-up; the integrator's solvers find the same rows at their first step.
  std::string redundancy;
  try {
    const RedundantRows redundant = FindRedundantRows(scene.model, state);
    if (!redundant.empty()) redundancy = redundant.Describe(scene.model);
  } catch (const NumericalError&) {
    // the first step fails the same way and reports it
  }

  std::unique_ptr<SceneCsv> csv;
  if (!args.out.empty()) {
    csv = std::make_unique<SceneCsv>(args.out, scene);
    csv->WriteRow(state);
  }
  ProgressBar progress(run.duration);
  const double cpu0 = ProcessCpuSeconds();
  const auto wall0 = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    RunTimes t;
    t.cpu = ProcessCpuSeconds() - cpu0;
    t.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    return t;
  };
  std::int64_t steps_taken = 0;
  try {
    for (std::int64_t n = 1; n <= plan.steps; ++n) {
      const double h = n == plan.steps ? plan.last_step : run.dt;
      // as Robot::Step: with error control each output interval is one controlled Advance
      if (run.options.rtol > 0.0) {
        integrator->Advance(&state, state.t + h, h);
      } else {
        integrator->Step(&state, h);
      }
      ++steps_taken;
      if (csv) csv->WriteRow(state);
      progress.Update(state.t);
    }
  } catch (const std::invalid_argument&) {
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
      kept = fmt::format("; {} keeps the {} row{} written", args.out, rows, rows == 1 ? "" : "s");
    }
    PrintError(fmt::format("{}: {}{}", args.robot.file, e.what(), kept));
    PrintSummary(args, scene, run, plan, *integrator, state, steps_taken, times,
                 fmt::format("numerical failure at t = {:.6g} s", e.time()), redundancy);
    return kExitNumericalFailure;
  }
  const RunTimes times = elapsed();
  progress.Clear();
  if (csv) csv->Close();
  PrintSummary(args, scene, run, plan, *integrator, state, steps_taken, times, "ok", redundancy);
  return kExitOk;
}

}  // namespace orthodyn::cli
