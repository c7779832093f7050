#include "command_dynamics.h"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <cmath>
#include <iostream>
#include <vector>

#include "exit_status.h"
#include "json_output.h"
#include "number_list.h"
#include "orthodyn/core/error.h"
#include "orthodyn/io/scene.h"
#include "scene_dynamics.h"

namespace orthodyn::cli {

CLI::App* AddDynamicsCommand(CLI::App* app, DynamicsArguments* args) {
  CLI::App* command = app->add_subcommand(
      "dynamics",
      "print the joint accelerations qdd for (q, v, tau), or at a scene's initial state, as one "
      "line of JSON");
  AddRobotArguments(command, &args->robot, /*base_state=*/true);
  // Required for a URDF, refused for a scene (its <state> and force elements say them), so
  // RunDynamics checks them once it knows which the file is.
  args->q_option =
      command->add_option("--q", args->q,
                          "joint positions in URDF order (movable joints, mimic followers "
                          "excluded), separated by spaces or commas; required for a URDF");
  args->v_option = command->add_option("--v", args->v, "joint velocities, same order");
  args->tau_option = command->add_option("--tau", args->tau, "joint efforts, same order");
  return command;
}

int RunDynamics(const DynamicsArguments& args) {
  if (IsSceneFile(args.robot.file)) return RunSceneDynamics(args);
  for (const auto& [option, flag] :
       {std::pair{args.q_option, "--q"}, std::pair{args.v_option, "--v"},
        std::pair{args.tau_option, "--tau"}}) {
    if (option != nullptr && option->count() == 0) {
      throw BadInput(fmt::format("{}: {} is required for a URDF", args.robot.file, flag));
    }
  }
  const BaseState base = ParseBaseState(args.robot);
  Robot robot = LoadRobot(args.robot);
  const Eigen::VectorXd q =
      ParseNumberVector(args.q, FlagLabel(args.robot, "--q"), robot.num_positions(),
                        "joint positions in URDF order, mimic followers excluded");
  const Eigen::VectorXd v =
      ParseNumberVector(args.v, FlagLabel(args.robot, "--v"), robot.num_velocities(),
                        "joint velocities in URDF order, mimic followers excluded");
  const Eigen::VectorXd tau =
      ParseNumberVector(args.tau, FlagLabel(args.robot, "--tau"), robot.num_velocities(),
                        "joint efforts in URDF order, mimic followers excluded");
  Eigen::VectorXd qdd;
  BaseAcceleration base_acceleration;
  try {
    if (robot.floating_base()) {
      qdd = robot.ForwardDynamics(q, v, tau, base.pose, base.twist, &base_acceleration);
    } else {
      qdd = robot.ForwardDynamics(q, v, tau);
    }
  } catch (const StateError& e) {
    throw BadInput(fmt::format("{}: state: {}", args.robot.file, e.what()));
  } catch (const NumericalError& e) {
    throw NumericalError(fmt::format("{}: {}", args.robot.file, e.what()), e.time(), e.element(),
                         e.iterations(), e.residual());
  }
  const bool finite = qdd.allFinite() && base_acceleration.omega_dot.allFinite() &&
                      base_acceleration.v_dot.allFinite();
  if (!finite) {
    throw NumericalError(
        fmt::format("{}: forward dynamics gave a non-finite acceleration (qdd = {})",
                    args.robot.file, fmt::streamed(qdd.transpose())),
        0.0, "");
  }

  std::string out = "{\"joints\": ";
  AppendJsonStrings(&out, robot.joint_names());
  const std::vector<std::string> coordinates = CoordinateNames(robot);
  if (coordinates.size() != robot.joint_names().size()) {
    out += ", \"coordinates\": ";
    AppendJsonStrings(&out, coordinates);
  }
  out += ", \"qdd\": ";
  AppendJsonNumbers(&out, qdd);
  if (robot.floating_base()) {
    out += ", \"base_acceleration\": {\"omega_dot\": ";
    AppendJsonNumbers(&out, base_acceleration.omega_dot);
    out += ", \"v_dot\": ";
    AppendJsonNumbers(&out, base_acceleration.v_dot);
    out += "}";
  }
  out += "}\n";
  std::cout << out << std::flush;
  return kExitOk;
}

}  // namespace orthodyn::cli
