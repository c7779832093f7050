#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>

#include "robot_setup.h"

namespace orthodyn::cli {

/// `orthodyn simulate FILE [--duration S] [--dt H] [--integrator NAME] [--rtol R] [--atol A]
/// [--h-min H] [--floating-base]
/// [--q0 ...] [--v0 ...] [--base-pose ...] [--base-twist ...] [--out traj.csv] [--batch N
/// [--threads T]]`
struct SimulateArguments {
  RobotArguments robot;
  double duration = 1.0;
  double dt = 1e-3;
  std::string integrator = "rattle";
  /// Error control (IntegratorOptions): off while rtol is 0; --h-min 0 means the default.
  double rtol = 0.0, atol = 1e-8, h_min = 0.0;
  std::string q0, v0;  ///< not given: zero
  CLI::Option* q0_option = nullptr;
  CLI::Option* v0_option = nullptr;
  std::string out;  ///< empty: no CSV
  /// --batch N and --threads T as written: parsed by RunSimulate (ParseCount), so that a bad value
  /// is BadInput naming the flag, like every other bad value.
  std::string batch, threads;
  CLI::Option* batch_option = nullptr;
  CLI::Option* threads_option = nullptr;
  /// Whether each setting was given: a scene's own values hold unless its flag is.
  CLI::Option* duration_option = nullptr;
  CLI::Option* dt_option = nullptr;
  CLI::Option* integrator_option = nullptr;
  CLI::Option* rtol_option = nullptr;
  CLI::Option* atol_option = nullptr;
  CLI::Option* h_min_option = nullptr;
};

/// How a run of `duration` is cut into steps of `dt`: `steps` steps, all of length dt except the
/// last, of length `last_step` (equal to dt when duration is a multiple of dt to 1e-9 relative).
struct StepPlan {
  std::int64_t steps = 0;
  double last_step = 0.0;
};

/// @throws BadInput for a duration or dt that is not positive and finite, dt > duration, or more
///   than 10¹² steps.
StepPlan PlanSteps(double duration, double dt);

/// The integrator and step policy that --integrator, --rtol, --atol and --h-min ask for.
RobotOptions SimulateRobotOptions(const SimulateArguments& args);

/// Registers the subcommand on `app`; the arguments land in `args`.
CLI::App* AddSimulateCommand(CLI::App* app, SimulateArguments* args);

/// Runs it: validates every argument, loads the robot and sets the initial state before --out is
/// opened (so bad input leaves no file), steps, and prints the summary on stdout.
/// @return kExitOk, or kExitNumericalFailure after a NumericalError (the rows written so far are
///   kept and stderr says so).
/// @throws BadInput, UrdfError, ... for bad input (RunReportingErrors maps them).
int RunSimulate(const SimulateArguments& args);

}  // namespace orthodyn::cli
