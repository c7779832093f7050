#include "scene_dynamics.h"

#include <fmt/format.h>

#include <Eigen/Core>
#include <iostream>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "exit_status.h"
#include "json_output.h"
#include "orthodyn/core/error.h"
#include "orthodyn/core/joint_space.h"
#include "orthodyn/core/math.h"
#include "orthodyn/io/scene.h"
#include "orthodyn/joints/registry.h"
#include "orthodyn/solvers/forward_dynamics.h"
#include "orthodyn/solvers/workspace.h"

namespace orthodyn::cli {
namespace {

void RefuseRobotFlags(const DynamicsArguments& args) {
  const RobotArguments& robot = args.robot;
  const std::pair<bool, const char*> flags[] = {
      {args.q_option != nullptr && args.q_option->count() > 0, "--q"},
      {args.v_option != nullptr && args.v_option->count() > 0, "--v"},
      {args.tau_option != nullptr && args.tau_option->count() > 0, "--tau"},
      {robot.floating_base, "--floating-base"},
      {robot.base_pose_given(), "--base-pose"},
      {robot.base_twist_given(), "--base-twist"}};
  for (const auto& [given, flag] : flags) {
    if (!given) continue;
    throw BadInput(fmt::format(
        "{}: {}: not with a scene file (the state is its <state>, the efforts its force "
        "elements, the floating base its <include floating_base>)",
        robot.file, flag));
  }
}

void AppendVectors(std::string* out, const std::vector<Vec3>& vectors) {
  out->push_back('[');
  for (size_t k = 0; k < vectors.size(); ++k) {
    if (k > 0) *out += ", ";
    AppendJsonNumbers(out, vectors[k]);
  }
  out->push_back(']');
}

}  // namespace

int RunSceneDynamics(const DynamicsArguments& args) {
  RefuseRobotFlags(args);
  JointRegistry registry = JointRegistry::WithBuiltins();
  const Scene scene = LoadSceneFile(args.robot.file, registry);
  const Model& model = scene.model;
  const State& state = scene.state;
  Workspace ws(model);
  try {
    CalcForwardDynamics(model, state, &ws);
  } catch (const NumericalError& e) {
    throw NumericalError(fmt::format("{}: {}", args.robot.file, e.what()), e.time(), e.element(),
                         e.iterations(), e.residual());
  }

  std::vector<std::string> bodies;
  std::vector<Vec3> a_ddot, omega_dot;
  for (int b = 0; b < model.num_bodies(); ++b) {
    const BodyIndex body(b);
    bodies.push_back(model.body(body).name());
    const Eigen::Map<const Mat34> X_ddot(ws.xddot.data() + kBodyCoords * b);
    a_ddot.push_back(X_ddot.col(3));
    // d/dt (Ṙ Rᵀ) = R̈ Rᵀ + Ṙ Ṙᵀ = j(ω̇); Ṙ Ṙᵀ is symmetric, so ω̇ is the skew part of R̈ Rᵀ.
    omega_dot.push_back(Vee(X_ddot.leftCols<3>() * state.R(body).transpose()));
  }
  // The tree joints' coordinates, where the tree joints reach the world (scene.h).
  std::optional<JointSpace> space;
  try {
    space.emplace(model, JointSpaceOptions{/*allow_free_bodies=*/true});
  } catch (const ModelError&) {
  }
  std::vector<std::string> joints, coordinates;
  Eigen::VectorXd qdd;
  if (space) {
    space->GetVelocityDerivatives(state, ws.xddot, &qdd);
    for (const JointIndex j : space->tree_joints()) {
      const Joint& joint = model.joint(j);
      joints.push_back(joint.name());
      const int nv = joint.num_velocities();
      for (int k = 0; k < nv; ++k) {
        coordinates.push_back(nv == 1 ? joint.name() : fmt::format("{}.{}", joint.name(), k));
      }
    }
  }
  const bool finite = ws.xddot.allFinite() && qdd.allFinite();
  if (!finite) {
    throw NumericalError(
        fmt::format("{}: forward dynamics gave a non-finite acceleration", args.robot.file), 0.0,
        "");
  }

  std::string out = "{\"scene\": ";
  AppendJsonString(&out, scene.name);
  out += fmt::format(", \"time\": {:.17g}, \"bodies\": ", state.t);
  AppendJsonStrings(&out, bodies);
  out += ", \"a_ddot\": ";
  AppendVectors(&out, a_ddot);
  out += ", \"omega_dot\": ";
  AppendVectors(&out, omega_dot);
  out += ", \"joints\": ";
  AppendJsonStrings(&out, joints);
  if (coordinates.size() != joints.size()) {
    out += ", \"coordinates\": ";
    AppendJsonStrings(&out, coordinates);
  }
  out += ", \"qdd\": ";
  AppendJsonNumbers(&out, qdd);
  out += "}\n";
  std::cout << out << std::flush;
  return kExitOk;
}

}  // namespace orthodyn::cli
