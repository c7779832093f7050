// <plugin> and <include>: what the scene brings in from other files, and how its names resolve.

#include <fmt/format.h>

#include <exception>

#include "orthodyn/core/error.h"
#include "orthodyn/joints/registry.h"
#include "scene_build.h"

namespace orthodyn::internal {

std::filesystem::path SceneBuild::Resolve(const std::string& path) const {
  const std::filesystem::path p(path);
  if (p.is_absolute() || base_directory.empty()) return p;
  return base_directory / p;
}

bool SceneBuild::HasFrame(const std::string& name) const {
  if (builder.FindBody(name)) return true;
  for (const UrdfInfo& info : urdfs) {
    if (info.FindFrame(name) != nullptr) return true;
  }
  return false;
}

SceneFrame SceneBuild::Frame(const SceneElement& e, const char* attribute) const {
  return Frame(e, attribute, doc.String(e, attribute));
}

SceneFrame SceneBuild::Frame(const SceneElement& e, const char* attribute,
                             const std::string& name) const {
  if (name == "world") return SceneFrame{};
  if (const std::optional<BodyIndex> b = builder.FindBody(name))
    return SceneFrame{*b, Mat34::Identity()};
  for (const UrdfInfo& info : urdfs) {
    if (const UrdfFrame* f = info.FindFrame(name)) return SceneFrame{f->body, f->X_BF};
  }
  doc.Fail(e, fmt::format("attribute '{}': unknown body or link '{}' (a <body> or a link of an "
                          "included URDF, or 'world')",
                          attribute, name));
}

JointIndex SceneBuild::Joint(const SceneElement& e, const char* attribute) const {
  return Joint(e, attribute, doc.String(e, attribute));
}

JointIndex SceneBuild::Joint(const SceneElement& e, const char* attribute,
                             const std::string& name) const {
  if (const std::optional<JointIndex> j = builder.FindJoint(name)) return *j;
  doc.Fail(e, fmt::format("attribute '{}': unknown joint '{}'", attribute, name));
}

void LoadPlugins(SceneBuild* build) {
  const SceneDocument& doc = build->doc;
  for (const SceneElement* e : Children(doc.root(), "plugin")) {
    doc.CheckAttributes(*e, {"library"});
    doc.CheckChildren(*e, {});
    const std::filesystem::path path = build->Resolve(doc.String(*e, "library"));
    try {
      build->registry.LoadPlugin(path);
    } catch (const std::exception& ex) {
      doc.Fail(*e, ex.what());
    }
  }
}

void AddIncludes(SceneBuild* build) {
  const SceneDocument& doc = build->doc;
  for (const SceneElement* e : Children(doc.root(), "include")) {
    doc.CheckAttributes(*e, {"urdf", "xyz", "rpy", "floating_base", "merge_fixed", "damping"});
    doc.CheckChildren(*e, {});
    UrdfOptions options;
    options.floating_base = doc.Bool(*e, "floating_base", false);
    options.merge_fixed = doc.Bool(*e, "merge_fixed", true);
    options.damping = ReadForcePath(doc, *e, "damping");
    options.root_pose = doc.Pose(*e);
    const std::filesystem::path path = build->Resolve(doc.String(*e, "urdf"));
    UrdfInfo info;
    try {
      info = AddUrdfFile(path, build->registry, options, &build->builder);
    } catch (const std::exception& ex) {
      doc.Fail(*e, ex.what());
    }
    // A free body of the robot (its floating base) starts at the include's pose: the robot as at
    // its zero configuration, moved by the pose.
    for (const BodyIndex b : info.free_bodies) {
      SceneBodyStart start;
      start.element = e;
      start.X = options.root_pose;
      build->starts[b] = start;
    }
    for (const std::string& w : info.warnings) {
      build->warnings.push_back(fmt::format("{}: <include>: {}", doc.Line(*e), w));
    }
    build->urdfs.push_back(std::move(info));
  }
}

}  // namespace orthodyn::internal
