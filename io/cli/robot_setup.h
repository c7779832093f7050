#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "orthodyn/io/robot.h"

namespace orthodyn::cli {

/// The arguments every command that loads a robot shares: FILE and --floating-base, and, for the
/// commands that take a state, --base-pose and --base-twist.
struct RobotArguments {
  std::string file;
  bool floating_base = false;
  std::string base_pose, base_twist;
  CLI::Option* base_pose_option = nullptr;  ///< null when the command has no base state
  CLI::Option* base_twist_option = nullptr;

  bool base_pose_given() const { return base_pose_option && base_pose_option->count() > 0; }
  bool base_twist_given() const { return base_twist_option && base_twist_option->count() > 0; }
};

/// The help text of --base-pose and --base-twist (also in io/cli/README.md).
extern const char* const kBasePoseHelp;
extern const char* const kBaseTwistHelp;

/// Adds FILE and --floating-base to `command`, and --base-pose / --base-twist when `base_state`.
void AddRobotArguments(CLI::App* command, RobotArguments* args, bool base_state);

/// The floating base's initial pose and twist, parsed from the arguments (identity at the origin,
/// at rest by default).
struct BaseState {
  BasePose pose;
  BaseTwist twist;
};

/// Parses --base-pose and --base-twist.
/// @throws BadInput naming the file and the flag: a flag given without --floating-base, or a
///   malformed value.
BaseState ParseBaseState(const RobotArguments& args);

/// Loads the robot, with a free root when --floating-base is given, and `options`' integrator.
/// @throws UrdfError as Robot::FromUrdfFile; BadInput if --base-pose or --base-twist is given
///   and the robot has no floating base after all (a massless root, a root named "world").
Robot LoadRobot(const RobotArguments& args, RobotOptions options = {});

/// "file: flag", the label of an option in messages, so that every message names the file.
std::string FlagLabel(const RobotArguments& args, const char* flag);

/// One name per entry of q (and v) in URDF order: the joint's name, or for a joint with several
/// coordinates (planar) name.0, name.1, ...
std::vector<std::string> CoordinateNames(const Robot& robot);

/// Sets the initial state; the overload with the base state applies to a floating base.
/// @throws BadInput (naming the file) for a StateError of Robot::SetState.
void SetInitialState(const RobotArguments& args, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                     const BaseState& base, Robot* robot);

}  // namespace orthodyn::cli
