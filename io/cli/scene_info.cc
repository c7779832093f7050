#include "scene_info.h"

#include <fmt/format.h>

#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "exit_status.h"
#include "orthodyn/core/error.h"
#include "orthodyn/core/force_element.h"
#include "orthodyn/core/joint_space.h"
#include "orthodyn/core/model.h"
#include "orthodyn/io/scene.h"
#include "orthodyn/joints/registry.h"
#include "orthodyn/solvers/redundant_rows.h"

namespace orthodyn::cli {
namespace {

std::string BodyName(const Model& model, BodyIndex b) {
  return b == kWorld ? "world" : model.body(b).name();
}

}  // namespace

int RunSceneInfo(const InfoArguments& args) {
  if (args.floating_base) {
    throw BadInput(fmt::format(
        "{}: --floating-base: not with a scene file (its <include floating_base> says it)",
        args.file));
  }
  JointRegistry registry = JointRegistry::WithBuiltins();
  const Scene scene = LoadSceneFile(args.file, registry);
  const Model& model = scene.model;

  std::string out;
  auto line = [&out](const std::string& text) { out += text + "\n"; };
  line(fmt::format("scene: {} ({})", scene.name.empty() ? "(unnamed)" : scene.name, args.file));
  line(fmt::format("included URDFs: {}", scene.urdfs.size()));
  for (const UrdfInfo& urdf : scene.urdfs) {
    line(fmt::format("  {} ({}): {} movable joints, {} left out, {} warnings", urdf.robot_name,
                     urdf.source, urdf.joint_names.size(), urdf.left_out.size(),
                     urdf.warnings.size()));
    for (const std::string& entry : urdf.left_out) line("    left out: " + OneLine(entry));
  }

  std::optional<JointSpace> space;
  try {
    space.emplace(model, JointSpaceOptions{/*allow_free_bodies=*/true});
  } catch (const ModelError&) {
    // tree joints in a cycle that does not reach the world: no joint coordinates (scene.h)
  }
  std::vector<bool> free(static_cast<size_t>(model.num_bodies()), false);
  if (space) {
    for (const BodyIndex b : space->free_bodies()) free[static_cast<size_t>(b.value())] = true;
  }
  double mass = 0.0;
  line(fmt::format("bodies: {}", model.num_bodies()));
  for (int b = 0; b < model.num_bodies(); ++b) {
    const Body& body = model.body(BodyIndex(b));
    mass += body.mass();
    std::string text = fmt::format("  {}: {:g} kg", body.name(), body.mass());
    if (body.is_particle()) text += ", particle";
    if (body.turns_freely()) text += " (nothing depends on its rotation: held at rest)";
    if (free[static_cast<size_t>(b)]) text += " (free body: no tree joint places it)";
    line(text);
  }
  line(fmt::format("total mass: {:g} kg", mass));

  int tree = 0;
  std::string joints;
  for (int j = 0; j < model.num_joints(); ++j) {
    const Joint& joint = model.joint(JointIndex(j));
    const bool in_tree = space && space->velocity_offset(JointIndex(j)) >= 0;
    tree += in_tree ? 1 : 0;
    std::string bodies;
    for (const BodyIndex b : joint.bodies()) {
      bodies += (bodies.empty() ? "" : " -> ") + BodyName(model, b);
    }
    joints +=
        fmt::format("  {}: {}, {}, {} rows{}\n", joint.name(), joint.type_name(),
                    bodies.empty() ? "(finds its own bodies)" : bodies, joint.num_rows(),
                    in_tree ? fmt::format(", tree joint ({} velocities)", joint.num_velocities())
                            : ", closes a loop or couples (no coordinates of its own)");
  }
  line(fmt::format("joints: {} ({} tree joints, {} others)", model.num_joints(), tree,
                   model.num_joints() - tree));
  out += joints;
  if (space) {
    line(fmt::format("tree coordinates: {} positions, {} velocities", space->num_positions(),
                     space->num_velocities()));
  } else {
    line("tree coordinates: none (the tree joints form a cycle that does not reach the world)");
  }

  const auto& elements = model.force_elements();
  line(fmt::format("force elements: {}", elements.size()));
  for (size_t i = 0; i < elements.size(); ++i) {
    const ForceElement& element = *elements[i];
    std::string text = fmt::format("  {}: {}", element.name(),
                                   model.is_compliant_element(i)
                                       ? "compliant rows (implicit in RATTLE and generalized-alpha)"
                                       : "explicit force");
    if (element.is_conservative()) text += ", conservative";
    if (element.depends_on_velocity()) text += ", velocity-dependent";
    line(text);
  }
  const Vec3& g = model.gravity();
  line(fmt::format("gravity: ({:g}, {:g}, {:g}) m/s^2", g.x(), g.y(), g.z()));
  line(fmt::format("rows: {} joint, {} orthonormality (6 per body), {} compliant",
                   model.num_joint_rows(), 6 * model.num_bodies(), model.num_compliant_rows()));
  try {
    line("redundant rows: " + FindRedundantRows(model, scene.state).Describe(model));
  } catch (const NumericalError& e) {
    line("redundant rows: not determined: forward dynamics at the initial state failed: " +
         OneLine(e.what()));
  }

  const SceneIntegrator& integrator = scene.integrator;
  std::string settings = fmt::format("integrator: {}, h {:g} s", integrator.name, integrator.h);
  if (integrator.options.rtol > 0.0) {
    settings += fmt::format(" (first trial step; error control: rtol {:g}, atol {:g})",
                            integrator.options.rtol, integrator.options.atol);
  }
  if (integrator.name == "generalized-alpha") {
    settings += fmt::format(", rho_infinity {:g}", integrator.rho_infinity);
  }
  line(settings);
  line(fmt::format("duration: {:g} s", scene.duration));
  std::string reference = std::string("reference: ") + SceneReferenceKindName(scene.reference.kind);
  if (!scene.reference.source.empty()) reference += " — " + OneLine(scene.reference.source);
  line(reference);
  line(fmt::format("warnings: {}", scene.warnings.size()));
  for (const std::string& entry : scene.warnings) line("  " + OneLine(entry));
  std::cout << out << std::flush;
  return kExitOk;
}

}  // namespace orthodyn::cli
