#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "robot_setup.h"

namespace orthodyn::cli {

/// `orthodyn dynamics FILE --q ... --v ... --tau ... [--floating-base --base-pose ...
/// --base-twist ...]`
struct DynamicsArguments {
  RobotArguments robot;
  std::string q, v, tau;
  CLI::Option* q_option = nullptr;
  CLI::Option* v_option = nullptr;
  CLI::Option* tau_option = nullptr;
};

/// Registers the subcommand on `app`; the arguments land in `args`.
CLI::App* AddDynamicsCommand(CLI::App* app, DynamicsArguments* args);

/// For a scene file, RunSceneDynamics (scene_dynamics.h). For a URDF, prints one JSON object on
/// one line: {"joints": [...], "qdd": [...]} in URDF order (and
/// "coordinates" when a joint has several), with a floating base also "base_acceleration":
/// {"omega_dot": [3], "v_dot": [3]} (world axes); numbers as %.17g.
/// @throws BadInput etc. for bad input; NumericalError if the solve fails or gives a non-finite
///   acceleration.
int RunDynamics(const DynamicsArguments& args);

}  // namespace orthodyn::cli
