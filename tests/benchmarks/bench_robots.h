// The robots the Robot/* and Peer/*/ benchmarks run, loaded the same way for every engine: the
// URDFs in the shared robots folder and the bundled arm, and chain10, a chain written here. Every
// robot has a fixed base (its root link welded to the world), so that joint-space engines that
// weld the root of a URDF (MuJoCo) simulate the same system.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "orthodyn/io/robot.h"

namespace orthodyn::bench {

struct RobotCase {
  std::filesystem::path path;
  std::string name;
};

/// Every *.urdf of ORTHODYN_SHARED_ROBOTS_DIR and ORTHODYN_BUNDLED_ROBOTS_DIR (a missing folder
/// adds none) and chain10, sorted by name.
std::vector<RobotCase> FindRobots();

/// A directory for files the benchmarks write (chain10, converted URDFs), made once per process
/// under the system's temporary directory and removed at exit.
const std::filesystem::path& ScratchDirectory();

/// The file's text. @throws std::runtime_error naming the file when it cannot be read.
std::string ReadText(const std::filesystem::path& path);

/// Removes every <tag ...>...</tag> and <tag .../> element (tag not nested in itself) from URDF
/// text. Only exact tag names match: "collision" leaves <collision_checking> alone.
std::string EraseElements(std::string xml, std::string_view tag);

/// The URDF's text as every engine gets it: without <mimic>. MuJoCo ignores <mimic> (it has
/// no exact joint coupling, only soft equality constraints), so a follower is an independent joint
/// there; removing the element makes orthodyn simulate that same system, the follower one more
/// coordinate of q instead of a coupling row.
std::string CommonUrdf(const RobotCase& c);

/// The robot with a fixed base, loaded from CommonUrdf.
Robot LoadRobot(const RobotCase& c);

/// A state away from singular poses: q in [−0.5, 0.5] (inside every shared robot's limits except
/// the panda's fingers, which stay at 0.02), v and τ in [−1, 1]; URDF order (robot.joint_names()).
void RandomInputs(const Robot& robot, Eigen::VectorXd* q, Eigen::VectorXd* v, Eigen::VectorXd* tau);

}  // namespace orthodyn::bench
