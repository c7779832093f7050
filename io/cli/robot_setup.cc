#include "robot_setup.h"

#include <fmt/format.h>

#include "base_state.h"
#include "exit_status.h"
#include "orthodyn/core/error.h"
#include "orthodyn/core/model.h"

namespace orthodyn::cli {

const char* const kBasePoseHelp =
    "floating base pose in the world: 6 numbers 'x y z roll pitch yaw' (URDF rpy, R = "
    "Rz(yaw) Ry(pitch) Rx(roll)) or 12 numbers 'x y z R00 R01 R02 R10 R11 R12 R20 R21 R22' (a "
    "proper rotation matrix, row-major); default: identity at the origin. Needs --floating-base";
const char* const kBaseTwistHelp =
    "floating base twist: 6 numbers 'wx wy wz vx vy vz', the angular velocity and the velocity "
    "of the base frame's origin, both in world axes; default: at rest. Needs --floating-base";

void AddRobotArguments(CLI::App* command, RobotArguments* args, bool base_state) {
  command
      ->add_option("FILE", args->file,
                   "the robot's URDF file (simulate also takes a scene file: an XML file "
                   "whose root element is <scene>)")
      ->required();
  command->add_flag("--floating-base", args->floating_base,
                    "make the root link a free body instead of welding it to the world");
  if (base_state) {
    args->base_pose_option = command->add_option("--base-pose", args->base_pose, kBasePoseHelp);
    args->base_twist_option = command->add_option("--base-twist", args->base_twist, kBaseTwistHelp);
  }
}

std::string FlagLabel(const RobotArguments& args, const char* flag) {
  return fmt::format("{}: {}", args.file, flag);
}

BaseState ParseBaseState(const RobotArguments& args) {
  BaseState base;
  for (const auto& [given, flag] : {std::pair{args.base_pose_given(), "--base-pose"},
                                    std::pair{args.base_twist_given(), "--base-twist"}}) {
    if (given && !args.floating_base) {
      throw BadInput(fmt::format(
          "{}: given without --floating-base (a fixed base is welded to the world and has no "
          "pose or twist of its own)",
          FlagLabel(args, flag)));
    }
  }
  if (args.base_pose_given())
    base.pose = ParseBasePose(args.base_pose, FlagLabel(args, "--base-pose"));
  if (args.base_twist_given()) {
    base.twist = ParseBaseTwist(args.base_twist, FlagLabel(args, "--base-twist"));
  }
  return base;
}

Robot LoadRobot(const RobotArguments& args, RobotOptions options) {
  options.urdf.floating_base = args.floating_base;
  options.rattle.track_energy = true;  // the simulate summary reports the energy balance
  Robot robot = Robot::FromUrdfFile(args.file, options);
  if (args.floating_base && !robot.floating_base() &&
      (args.base_pose_given() || args.base_twist_given())) {
    std::string why;
    for (const std::string& entry : robot.info().left_out) {
      if (entry.rfind("floating_base:", 0) == 0) why = "; " + entry;
    }
    throw BadInput(
        fmt::format("{}: --base-pose / --base-twist given, but the robot has no floating base{}",
                    args.file, why));
  }
  return robot;
}

std::vector<std::string> CoordinateNames(const Robot& robot) {
  std::vector<std::string> names;
  const UrdfInfo& info = robot.info();
  for (size_t k = 0; k < info.joint_names.size(); ++k) {
    const int n = robot.model().joint(info.joints[k]).num_positions();
    if (n == 1) {
      names.push_back(info.joint_names[k]);
    } else {
      for (int i = 0; i < n; ++i) names.push_back(fmt::format("{}.{}", info.joint_names[k], i));
    }
  }
  if (static_cast<int>(names.size()) != robot.num_positions()) {
    // a joint type whose coordinates do not map one to one: number them instead
    names.clear();
    for (int i = 0; i < robot.num_positions(); ++i) names.push_back(fmt::format("{}", i));
  }
  return names;
}

void SetInitialState(const RobotArguments& args, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                     const BaseState& base, Robot* robot) {
  try {
    if (robot->floating_base()) {
      robot->SetState(q, v, base.pose, base.twist);
    } else {
      robot->SetState(q, v);
    }
  } catch (const StateError& e) {
    throw BadInput(fmt::format("{}: initial state: {}", args.file, e.what()));
  }
}

}  // namespace orthodyn::cli
