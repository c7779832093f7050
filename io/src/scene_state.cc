// The initial state: free bodies where the scene puts them, then the tree joints' coordinates
// (scene.h, "Initial state").

#include <fmt/format.h>

#include <Eigen/Core>
#include <exception>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "orthodyn/core/error.h"
#include "orthodyn/core/joint_space.h"
#include "orthodyn/io/scene_error.h"
#include "scene_build.h"

namespace orthodyn::internal {
namespace {

void Place(const SceneDocument& doc, const SceneBodyStart& start, BodyIndex b, State* state) {
  try {
    state->SetBody(b, start.X.leftCols<3>(), start.X.col(3), start.omega, start.v,
                   VelocityFrame::kWorldAxes);
  } catch (const std::exception& ex) {
    doc.Fail(*start.element, ex.what());
  }
}

}  // namespace

void SetInitialState(const SceneBuild& build, Scene* scene) {
  const SceneDocument& doc = build.doc;
  const Model& model = scene->model;
  std::map<BodyIndex, SceneBodyStart> starts = build.starts;
  std::vector<const SceneElement*> joint_values;
  const std::vector<const SceneElement*> states = Children(doc.root(), "state");
  for (const SceneElement* s : states) {
    doc.CheckAttributes(*s, {});
    doc.CheckChildren(*s, {"body", "joint"});
    for (const SceneElement* e : Children(*s, "body")) {
      doc.CheckAttributes(*e, {"name", "xyz", "rpy", "omega", "v"});
      doc.CheckChildren(*e, {});
      const std::string name = doc.String(*e, "name");
      const std::optional<BodyIndex> b = model.FindBody(name);
      if (!b) doc.Fail(*e, fmt::format("unknown body '{}'", name));
      SceneBodyStart start;
      start.element = e;
      start.X = doc.Pose(*e);
      start.omega = doc.Vector(*e, "omega", Vec3::Zero());
      start.v = doc.Vector(*e, "v", Vec3::Zero());
      start.explicit_pose = true;
      starts[*b] = start;
    }
    for (const SceneElement* e : Children(*s, "joint")) joint_values.push_back(e);
  }

  State& state = scene->state;
  std::optional<JointSpace> space;
  try {
    space.emplace(model, JointSpaceOptions{/*allow_free_bodies=*/true});
  } catch (const ModelError&) {
    // tree joints in a cycle: no joint coordinates; every body where its element puts it
  }
  if (!space) {
    if (!joint_values.empty()) {
      doc.Fail(*joint_values[0],
               "joint coordinates need a tree of joints from the world, and the scene's joints "
               "form a cycle without one; give the bodies' poses instead");
    }
    for (const auto& [b, start] : starts) Place(doc, start, b, &state);
    return;
  }

  std::vector<bool> is_free(static_cast<size_t>(model.num_bodies()), false);
  for (const BodyIndex b : space->free_bodies()) is_free[static_cast<size_t>(b.value())] = true;
  for (const auto& [b, start] : starts) {
    if (is_free[static_cast<size_t>(b.value())]) {
      Place(doc, start, b, &state);
      continue;
    }
    if (!start.explicit_pose) continue;
    std::string joint;
    for (const JointIndex j : space->tree_joints()) {
      if (model.joint(j).bodies()[1] == b) joint = model.joint(j).name();
    }
    doc.Fail(*start.element,
             fmt::format("body '{}' is placed by its tree joint '{}': give that joint's "
                         "coordinates in <state><joint name=\"{}\" q=... v=...> instead of the "
                         "body's pose or velocity",
                         model.body(b).name(), joint, joint));
  }

  Eigen::VectorXd q = Eigen::VectorXd::Zero(space->num_positions());
  Eigen::VectorXd v = Eigen::VectorXd::Zero(space->num_velocities());
  std::map<JointIndex, const SceneElement*> seen;
  for (const SceneElement* e : joint_values) {
    doc.CheckAttributes(*e, {"name", "q", "v"});
    doc.CheckChildren(*e, {});
    const std::string name = doc.String(*e, "name");
    const std::optional<JointIndex> j = model.FindJoint(name);
    if (!j) doc.Fail(*e, fmt::format("unknown joint '{}'", name));
    if (!seen.emplace(*j, e).second) {
      doc.Fail(*e, fmt::format("joint '{}' has its coordinates set already, at {}", name,
                               doc.Line(*seen[*j])));
    }
    const int q0 = space->position_offset(*j), v0 = space->velocity_offset(*j);
    if (q0 < 0) {
      doc.Fail(*e, fmt::format("joint '{}' is not a tree joint (it closes a loop, or places no "
                               "body): it has no coordinates of its own",
                               name));
    }
    const Joint& joint = model.joint(*j);
    for (const auto& [attribute, offset, n, total] :
         {std::tuple{"q", q0, joint.num_positions(), &q},
          std::tuple{"v", v0, joint.num_velocities(), &v}}) {
      if (!e->Attribute(attribute)) continue;
      const std::vector<double> values = doc.Numbers(*e, attribute);
      if (static_cast<int>(values.size()) != n) {
        doc.Fail(*e,
                 fmt::format("attribute '{}': expected {} number{} for the {} joint, got {}",
                             attribute, n, n == 1 ? "" : "s", joint.type_name(), values.size()));
      }
      for (int k = 0; k < n; ++k) (*total)(offset + k) = values[static_cast<size_t>(k)];
    }
  }
  try {
    space->SetState(q, v, &state);
  } catch (const std::exception& ex) {
    const SceneElement& at = states.empty() ? doc.root() : *states[0];
    doc.Fail(at, fmt::format("initial state: {}", ex.what()));
  }
}

}  // namespace orthodyn::internal
