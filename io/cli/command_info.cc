#include "command_info.h"

#include <fmt/format.h>

#include <iostream>
#include <set>
#include <string_view>
#include <vector>

#include "exit_status.h"
#include "orthodyn/core/model.h"
#include "orthodyn/io/scene.h"
#include "orthodyn/io/urdf_loader.h"
#include "orthodyn/joints/registry.h"
#include "robot_setup.h"
#include "scene_info.h"

namespace orthodyn::cli {
namespace {

// "1.5" for one entry, "(1, 2, 3)" for several
std::string FormatValues(const std::vector<double>& x) {
  if (x.size() == 1) return fmt::format("{:g}", x[0]);
  std::string out = "(";
  for (size_t k = 0; k < x.size(); ++k) out += fmt::format("{}{:g}", k > 0 ? ", " : "", x[k]);
  return out + ")";
}

std::string Join(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

struct Units {
  const char* position;
  const char* effort;
  const char* velocity;
};

Units UnitsOf(std::string_view type) {
  if (type == "revolute") return {" rad", " N·m", " rad/s"};
  if (type == "prismatic") return {" m", " N", " m/s"};
  return {"", "", ""};  // planar: mixed lengths and an angle
}

// "revolute, position [-3.14, 3.14] rad, effort 150 N·m, velocity 3.15 rad/s"
std::string DescribeJoint(const Joint& joint, double friction, bool damped) {
  const JointSpec& spec = joint.spec();
  const Units units = UnitsOf(spec.type);
  // URDF continuous is the registry's revolute without position limits
  std::string text = spec.type == "revolute" && spec.lower.empty() ? "continuous" : spec.type;
  if (!spec.lower.empty() || !spec.upper.empty()) {
    text += fmt::format(", position [{}, {}]{}", FormatValues(spec.lower), FormatValues(spec.upper),
                        units.position);
  }
  if (!spec.effort_limit.empty()) {
    text += fmt::format(", effort {}{}", FormatValues(spec.effort_limit), units.effort);
  }
  if (!spec.velocity_limit.empty()) {
    text += fmt::format(", velocity {}{}", FormatValues(spec.velocity_limit), units.velocity);
  }
  if (damped) text += ", damped (simulated)";
  if (friction > 0.0) text += fmt::format(", friction {:g} (recorded, not simulated)", friction);
  return text;
}

}  // namespace

CLI::App* AddInfoCommand(CLI::App* app, InfoArguments* args) {
  CLI::App* command = app->add_subcommand(
      "info", "print the bodies, joints, masses and couplings of a URDF or a scene");
  command->add_option("FILE", args->file, "the robot's URDF file, or a scene file")->required();
  command->add_flag("--floating-base", args->floating_base,
                    "make the root link a free body instead of welding it to the world");
  return command;
}

int RunInfo(const InfoArguments& args) {
  if (IsSceneFile(args.file)) return RunSceneInfo(args);
  const JointRegistry registry = JointRegistry::WithBuiltins();
  UrdfOptions options;
  options.floating_base = args.floating_base;
  const UrdfModel robot = LoadUrdfFile(args.file, registry, options);
  const Model& model = robot.model;

  std::string out;
  auto line = [&out](const std::string& text) { out += text + "\n"; };
  line(fmt::format("robot: {} ({})", robot.robot_name, args.file));

  // the part welded to the world: the links whose frames sit on kWorld
  std::vector<std::string> welded;
  for (const UrdfFrame& f : robot.frames) {
    if (f.body == kWorld) welded.push_back(f.name);
  }
  const std::set<int> free([&] {
    std::set<int> s;
    for (BodyIndex b : robot.free_bodies) s.insert(b.value());
    return s;
  }());
  if (welded.empty()) {
    line("base: floating (nothing is welded to the world)");
  } else {
    line(fmt::format("base: fixed; welded to the world: {} (link{} of the world, not bodies)",
                     Join(welded), welded.size() == 1 ? "" : "s"));
  }

  line(fmt::format("bodies: {} (after merging fixed joints)", model.num_bodies()));
  double moving_mass = 0.0;
  for (int b = 0; b < model.num_bodies(); ++b) {
    const Body& body = model.body(BodyIndex(b));
    moving_mass += body.mass();
    std::vector<std::string> merged;
    for (const UrdfFrame& f : robot.frames) {
      if (f.body == BodyIndex(b) && f.name != body.name()) merged.push_back(f.name);
    }
    std::string text = fmt::format("  {}: {:g} kg", body.name(), body.mass());
    if (!merged.empty()) text += fmt::format(" (merged links: {})", Join(merged));
    if (free.count(b) > 0) text += " (free body: 6 degrees of freedom)";
    line(text);
  }

  std::set<std::string> damped;
  for (const auto& element : model.force_elements()) {
    const std::string& name = element->name();
    const std::string_view suffix = ".damping";
    if (name.size() > suffix.size() &&
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) {
      damped.insert(name.substr(0, name.size() - suffix.size()));
    }
  }
  int dof = 0;
  line(fmt::format("joints: {} movable{}", robot.joint_names.size() + robot.mimics.size(),
                   robot.mimics.empty()
                       ? std::string()
                       : fmt::format(" ({} of them mimic followers)", robot.mimics.size())));
  for (size_t k = 0; k < robot.joint_names.size(); ++k) {
    const Joint& joint = model.joint(robot.joints[k]);
    dof += joint.num_velocities();
    const double friction = k < robot.friction.size() ? robot.friction[k] : 0.0;
    line(fmt::format("  {}: {}", robot.joint_names[k],
                     DescribeJoint(joint, friction, damped.count(robot.joint_names[k]) > 0)));
  }
  for (const UrdfMimic& m : robot.mimics) {
    const Joint& joint = model.joint(m.follower_joint);
    line(fmt::format("  {}: {} (mimic follower of {})", m.follower,
                     DescribeJoint(joint, 0.0, damped.count(m.follower) > 0), m.leader));
  }
  const int free_dof = 6 * static_cast<int>(robot.free_bodies.size());
  if (free_dof > 0) {
    line(fmt::format("degrees of freedom: {} ({} of joints + {} of free bodies)", dof + free_dof,
                     dof, free_dof));
  } else {
    line(fmt::format("degrees of freedom: {}", dof));
  }
  if (welded.empty()) {
    line(
        fmt::format("total mass (moving): {:g} kg (nothing is welded to the world: all of the "
                    "URDF's mass moves)",
                    moving_mass));
  } else {
    line(fmt::format("total mass (moving): {:g} kg (without the links welded to the world: {})",
                     moving_mass, Join(welded)));
  }

  line(fmt::format("mimic couplings: {}", robot.mimics.size()));
  for (const UrdfMimic& m : robot.mimics) {
    line(fmt::format("  {} = {:g}·{} + {:g}", m.follower, m.multiplier, m.leader, m.offset));
  }
  line(fmt::format("left out: {}", robot.left_out.size()));
  for (const std::string& entry : robot.left_out) line("  " + OneLine(entry));
  line(fmt::format("warnings: {}", robot.warnings.size()));
  for (const std::string& entry : robot.warnings) line("  " + OneLine(entry));
  line("notes:");
  line("  joint limits and efforts are recorded, not enforced");
  line("  joint friction is recorded, not simulated");
  std::cout << out << std::flush;
  return kExitOk;
}

}  // namespace orthodyn::cli
