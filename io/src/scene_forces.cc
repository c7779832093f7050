// <gravity> and the force elements: joint spring-dampers, point-to-point spring-dampers, joint
// efforts (constant or tabulated over time), and a plugin's force elements (<force type>).

#include <fmt/format.h>

#include <Eigen/Core>
#include <exception>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "orthodyn/core/joint.h"
#include "orthodyn/core/joint_force_elements.h"
#include "orthodyn/io/scene_error.h"
#include "orthodyn/joints/registry.h"
#include "scene_build.h"

namespace orthodyn::internal {
namespace {

Eigen::VectorXd ToVector(const std::vector<double>& values) {
  return Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
}

// n numbers from attribute `name` (n zeros when it is absent and `fallback_zero`).
Eigen::VectorXd Sized(const SceneDocument& doc, const SceneElement& e, const char* name, int n,
                      const std::string& joint, bool fallback_zero) {
  if (!e.Attribute(name) && fallback_zero) return Eigen::VectorXd::Zero(n);
  const std::vector<double> values = doc.Numbers(e, name);
  if (static_cast<int>(values.size()) != n) {
    doc.Fail(e, fmt::format("attribute '{}': expected {} number{} (one per {} of joint '{}'), "
                            "got {}",
                            name, n, n == 1 ? "" : "s",
                            std::string(name) == "rest" ? "position" : "velocity", joint,
                            values.size()));
  }
  return ToVector(values);
}

double Nonnegative(const SceneDocument& doc, const SceneElement& e, const char* name) {
  const double value = doc.Number(e, name, 0.0);
  if (value < 0.0) doc.Fail(e, fmt::format("attribute '{}' = {}: must be >= 0", name, value));
  return value;
}

std::string NewForceName(SceneBuild* build, const SceneElement& e) {
  const std::string name = build->doc.String(e, "name");
  if (!build->force_names.insert(name).second) {
    build->doc.Fail(e, "duplicate name: a force element has it already");
  }
  return name;
}

// <force name type bodies joints> with <param> children: a force-element type a plugin registered.
void AddPluginForceElement(SceneBuild* build, const SceneElement& e) {
  const SceneDocument& doc = build->doc;
  doc.CheckAttributes(e, {"name", "type", "bodies", "joints"});
  doc.CheckChildren(e, {"param"});
  ForceElementSpec spec;
  spec.name = NewForceName(build, e);
  spec.type = doc.String(e, "type");
  spec.source = doc.Line(e);
  if (!build->registry.ContainsForceElement(spec.type)) {
    const std::vector<std::string> known = build->registry.force_element_types();
    doc.Fail(e, fmt::format("unknown force element type '{}' (registered: {}; a plugin's types "
                            "need its <plugin>)",
                            spec.type,
                            known.empty() ? "none" : fmt::format("{}", fmt::join(known, ", "))));
  }
  for (const std::string& body : doc.Names(e, "bodies")) {
    const SceneFrame frame = build->Frame(e, "bodies", body);
    spec.bodies.push_back(frame.body);
    spec.body_frames.push_back(frame.X_BF);
  }
  for (const std::string& joint : doc.Names(e, "joints")) {
    spec.joints.push_back(build->Joint(e, "joints", joint));
  }
  ReadParams(doc, e, "force element", &spec.attributes);
  std::unique_ptr<ForceElement> element;
  try {
    element = build->registry.CreateForceElement(spec, build->builder);
  } catch (const std::exception& ex) {
    FailFromSpec(doc, e, ex);
  }
  build->builder.AddForceElement(std::move(element));
}

}  // namespace

ForcePath ReadForcePath(const SceneDocument& doc, const SceneElement& e, const char* attribute) {
  const std::optional<std::string> path = doc.OptionalString(e, attribute);
  if (!path || *path == "compliant") return ForcePath::kCompliant;
  if (*path == "explicit") return ForcePath::kExplicit;
  doc.Fail(e,
           fmt::format("attribute '{}' = '{}': expected compliant or explicit", attribute, *path));
}

void SetGravity(SceneBuild* build) {
  const SceneDocument& doc = build->doc;
  Vec3 g(0.0, 0.0, -9.81);  // as UrdfOptions: a scene without <gravity> falls as a URDF does
  for (const SceneElement* e : Children(doc.root(), "gravity")) {
    doc.CheckAttributes(*e, {"xyz"});
    doc.CheckChildren(*e, {});
    g = doc.Vector(*e, "xyz");
  }
  build->builder.SetGravity(g);
}

void AddForceElements(SceneBuild* build) {
  const SceneDocument& doc = build->doc;
  for (const SceneElement* e : Children(doc.root())) {
    const std::string tag = e->Name();
    try {
      if (tag == "joint_spring_damper") {
        doc.CheckAttributes(*e, {"name", "joint", "stiffness", "damping", "rest", "path"});
        doc.CheckChildren(*e, {});
        const std::string name = NewForceName(build, *e);
        const JointIndex j = build->Joint(*e, "joint");
        const Joint& joint = build->builder.joint(j);
        if (joint.num_positions() != joint.num_velocities() || joint.num_positions() == 0) {
          doc.Fail(*e, fmt::format("joint '{}' ({}) has {} positions and {} velocities; a joint "
                                   "spring-damper needs as many of each, at least one",
                                   joint.name(), joint.type_name(), joint.num_positions(),
                                   joint.num_velocities()));
        }
        build->builder.AddForceElement(std::make_unique<JointSpringDamper>(
            name, j, Nonnegative(doc, *e, "stiffness"), Nonnegative(doc, *e, "damping"),
            Sized(doc, *e, "rest", joint.num_positions(), joint.name(), true),
            ReadForcePath(doc, *e, "path")));
      } else if (tag == "point_spring_damper") {
        doc.CheckAttributes(*e, {"name", "body_a", "point_a", "body_b", "point_b", "stiffness",
                                 "damping", "rest_length", "path"});
        doc.CheckChildren(*e, {});
        const std::string name = NewForceName(build, *e);
        const SceneFrame a = build->Frame(*e, "body_a");
        const SceneFrame b = build->Frame(*e, "body_b");
        // the points are written in the named link's frame
        const Vec3 p_a =
            a.X_BF.leftCols<3>() * doc.Vector(*e, "point_a", Vec3::Zero()) + a.X_BF.col(3);
        const Vec3 p_b =
            b.X_BF.leftCols<3>() * doc.Vector(*e, "point_b", Vec3::Zero()) + b.X_BF.col(3);
        if (a.body == b.body) doc.Fail(*e, "body_a and body_b are the same body");
        build->builder.AddForceElement(std::make_unique<PointSpringDamper>(
            name, a.body, p_a, b.body, p_b, Nonnegative(doc, *e, "stiffness"),
            Nonnegative(doc, *e, "damping"), Nonnegative(doc, *e, "rest_length"),
            ReadForcePath(doc, *e, "path")));
      } else if (tag == "effort") {
        doc.CheckAttributes(*e, {"name", "joint", "value"});
        doc.CheckChildren(*e, {"sample"});
        const std::string name = NewForceName(build, *e);
        const JointIndex j = build->Joint(*e, "joint");
        const Joint& joint = build->builder.joint(j);
        const int nv = joint.num_velocities();
        const std::vector<const SceneElement*> samples = Children(*e, "sample");
        if (e->Attribute("value") != nullptr) {
          if (!samples.empty()) {
            doc.Fail(*e, "both a constant 'value' and <sample> elements: give one or the other");
          }
          build->builder.AddForceElement(std::make_unique<JointEffort>(
              name, j, Sized(doc, *e, "value", nv, joint.name(), false)));
          continue;
        }
        if (samples.empty()) {
          doc.Fail(*e,
                   "missing required attribute 'value' (a constant effort) or <sample t=... "
                   "value=.../> elements (an effort tabulated over time)");
        }
        std::vector<double> times;
        Eigen::MatrixXd values(nv, static_cast<Eigen::Index>(samples.size()));
        for (const SceneElement* sample : samples) {
          doc.CheckAttributes(*sample, {"t", "value"});
          doc.CheckChildren(*sample, {});
          const double t = doc.Number(*sample, "t");
          if (!times.empty() && !(t > times.back())) {
            doc.Fail(*sample, fmt::format("attribute 't' = {}: sample times must increase (the "
                                          "previous one is {})",
                                          t, times.back()));
          }
          values.col(static_cast<Eigen::Index>(times.size())) =
              Sized(doc, *sample, "value", nv, joint.name(), false);
          times.push_back(t);
        }
        build->builder.AddForceElement(
            std::make_unique<TabulatedJointEffort>(name, j, std::move(times), std::move(values)));
      } else if (tag == "force") {
        AddPluginForceElement(build, *e);
      }
    } catch (const SceneError&) {
      throw;
    } catch (const std::exception& ex) {
      doc.Fail(*e, ex.what());
    }
  }
}

}  // namespace orthodyn::internal
