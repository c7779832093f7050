#pragma once

// What the stages of loading a scene share while the model is being built: the document, the
// builder, the included URDFs and how a name in the scene (a body, a URDF link, `world`, a joint)
// resolves. One stage per file: scene_include.cc (<plugin>, <include>), scene_bodies_joints.cc
// (<body>, <joint>), scene_forces.cc (<gravity>, springs, dampers, efforts, plugins' <force>), then
// on the built model scene_state.cc (the initial state) and scene_settings.cc (<integrator>,
// <duration>, <output>). scene_loader.cc runs them in that order.

#include <exception>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "orthodyn/core/model.h"
#include "orthodyn/core/types.h"
#include "orthodyn/io/scene.h"
#include "orthodyn/io/urdf_loader.h"
#include "scene_document.h"

namespace orthodyn {
class JointRegistry;
}

namespace orthodyn::internal {

/// A frame F rigidly attached to a body B (or the world): X_BF.
struct SceneFrame {
  BodyIndex body = kWorld;
  Mat34 X_BF = Mat34::Identity();
};

/// Where a body's initial pose and velocity (world axes) were written.
struct SceneBodyStart {
  const SceneElement* element = nullptr;  ///< the <body>, <state><body> or <include> that says so
  Mat34 X = Mat34::Identity();
  Vec3 omega = Vec3::Zero(), v = Vec3::Zero();
  /// True when the element sets the pose explicitly (not the identity by default): refused for a
  /// body that a tree joint places.
  bool explicit_pose = false;
};

struct SceneBuild {
  SceneBuild(const SceneDocument& document, std::filesystem::path base, JointRegistry* joints)
      : doc(document), base_directory(std::move(base)), registry(*joints) {}

  const SceneDocument& doc;
  std::filesystem::path base_directory;
  JointRegistry& registry;
  ModelBuilder builder;
  std::vector<UrdfInfo> urdfs;
  std::map<BodyIndex, SceneBodyStart> starts;  ///< bodies whose start the scene sets
  std::set<std::string> force_names;
  std::vector<std::string> warnings;

  /// A path in the scene, relative to the scene file's directory.
  std::filesystem::path Resolve(const std::string& path) const;
  /// `world`, a body, or a URDF link (merged links too), from attribute `attribute` of e.
  /// @throws SceneError naming the attribute and the unknown name.
  SceneFrame Frame(const SceneElement& e, const char* attribute) const;
  /// The same for one name of a list that attribute `attribute` of e gives.
  SceneFrame Frame(const SceneElement& e, const char* attribute, const std::string& name) const;
  /// A joint named by attribute `attribute` of e.
  JointIndex Joint(const SceneElement& e, const char* attribute) const;
  JointIndex Joint(const SceneElement& e, const char* attribute, const std::string& name) const;
  /// True when a name is taken by a body or a URDF link.
  bool HasFrame(const std::string& name) const;
};

void LoadPlugins(SceneBuild* build);
void AddIncludes(SceneBuild* build);
void AddBodies(SceneBuild* build);
void AddJoints(SceneBuild* build);
void AddForceElements(SceneBuild* build);
void SetGravity(SceneBuild* build);

/// The initial state of the built model (scene.h, "Initial state").
void SetInitialState(const SceneBuild& build, Scene* scene);
/// <integrator>, <duration>, <output>, checked against the built model.
void ReadSettings(const SceneDocument& doc, Scene* scene);
/// The attributes of an <integrator> (or a reference's <self>) into *out, over its defaults.
void ReadIntegrator(const SceneDocument& doc, const SceneElement& e, SceneIntegrator* out);
/// <reference> (scene_reference.h), checked against the built model and its initial state: after
/// ReadSettings (it needs the duration).
void ReadReference(const SceneDocument& doc, Scene* scene);

/// Rethrows what a registry or a plugin's factory threw for element e as a SceneError: as it is
/// when the message starts with the spec's Label() (file and line already), else prefixed by e's.
[[noreturn]] void FailFromSpec(const SceneDocument& doc, const SceneElement& e,
                               const std::exception& ex);

/// The <param name value> children of e into *attributes (a plugin's parameters); `owner` names
/// what has them in the message for a duplicate ("joint", "force element").
void ReadParams(const SceneDocument& doc, const SceneElement& e, const char* owner,
                std::map<std::string, std::string>* attributes);

/// ForcePath from `attribute` ("compliant", the default, or "explicit").
ForcePath ReadForcePath(const SceneDocument& doc, const SceneElement& e, const char* attribute);

}  // namespace orthodyn::internal
