#pragma once

/// @file
/// The scene file: what URDF cannot say (free bodies and particles, joints of every registered
/// type and loop closures, springs, dampers and efforts (constant or tabulated over time),
/// gravity, the initial state, the integrator and its settings, the duration and the outputs),
/// with URDF robots included by reference. The format is documented in io/cli/README.md ("Scene
/// files").
///
/// Why XML, read with tinyxml2: URDF users read XML already, and a scene sits next to the URDFs
/// it includes; tinyxml2 is packaged in Debian (libtinyxml2-dev) and keeps each element's line
/// (XMLElement::GetLineNum()), so every error names `file:line: element 'name': problem`. (YAML,
/// through yaml-cpp, would have suited ROS parameter files, but a scene is a tree of named elements
/// with attributes, which is what XML and URDF already are.)
///
/// @code
///   JointRegistry registry = JointRegistry::WithBuiltins();
///   Scene scene = LoadSceneFile("examples/scenes/pendulum.xml", registry);
///   std::unique_ptr<Integrator> integrator = MakeIntegrator(scene.integrator.name, scene.model,
///                                                           scene.integrator.options);
///   integrator->Advance(&scene.state, scene.duration, scene.integrator.h);
/// @endcode

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "orthodyn/core/model.h"
#include "orthodyn/core/state.h"
#include "orthodyn/core/types.h"
#include "orthodyn/export.h"
#include "orthodyn/io/scene_error.h"
#include "orthodyn/io/scene_reference.h"
#include "orthodyn/io/urdf_loader.h"
#include "orthodyn/solvers/integrator.h"

namespace orthodyn {

class JointRegistry;

/// <output bodies joints multipliers>: what a run writes besides time.
struct SceneOutput {
  std::vector<BodyIndex> bodies;  ///< each body's pose X = [R | a] (12 coordinates)
  /// Tree joints whose coordinates (q, v) are written (JointSpace order within each joint).
  std::vector<JointIndex> joints;
  /// Multipliers: a joint's (its reaction), a body's orthonormality multiplier Λ (its internal
  /// stress).
  std::vector<JointIndex> joint_multipliers;
  std::vector<BodyIndex> body_multipliers;
};

/// A loaded scene: the built model and everything the file says about running it.
///
/// Initial state. Every body starts where its <body> (or its <state><body>) puts it, at the
/// identity otherwise; a URDF's free bodies (a floating base) start at the <include> pose. Then
/// the tree joints (JointSpace, free bodies allowed) place their child bodies from the joint
/// coordinates of <state><joint> (zero where not given), relative to their parents, so that every
/// tree joint holds to round-off; a pose given for a body that a tree joint places is an error.
/// (Only when the tree joints form a cycle that does not reach the world are there no joint
/// coordinates; then every body starts at its pose.) Loop-closing joints are not solved for: the
/// coordinates must close the loops (the engine's first step corrects round-off, not a gap).
struct ORTHODYN_EXPORT Scene {
  explicit Scene(Model built);

  std::string name;    ///< <scene name>, or empty
  std::string source;  ///< the file as given, or the name passed to LoadSceneString
  Model model;
  State state;  ///< the initial state (t = 0)
  SceneIntegrator integrator;
  double duration = 1.0;  ///< <duration value>, seconds
  SceneOutput output;
  /// <reference>: what a run is compared with and how its error is measured (scene_reference.h);
  /// kind kNone without one.
  SceneReference reference;
  /// One per <include>, in document order.
  std::vector<UrdfInfo> urdfs;
  /// The included URDFs' warnings, the scene's bodies' (body.h) and the model's, each prefixed
  /// with its file and line.
  std::vector<std::string> warnings;
};

/// Reads and loads a scene file; relative paths in it (<include urdf>, <plugin library>) are
/// relative to the file's directory. Plugins are loaded into `registry` before any joint is made.
/// @throws SceneError `file:line: element 'name': problem` (see scene_error.h); nothing is built
///   unless the whole file is valid.
ORTHODYN_EXPORT Scene LoadSceneFile(const std::filesystem::path& path, JointRegistry& registry);

/// Loads scene text; `source` stands for the file in messages, and relative paths are relative
/// to `base_directory` (the working directory when empty).
ORTHODYN_EXPORT Scene LoadSceneString(const std::string& xml, JointRegistry& registry,
                                      std::string_view source = "<string>",
                                      const std::filesystem::path& base_directory = {});

/// True when the file is XML whose root element is <scene> (how the command line tells a scene
/// from a URDF, whatever the extension); false for anything else, an unreadable file included.
ORTHODYN_EXPORT bool IsSceneFile(const std::filesystem::path& path);

}  // namespace orthodyn
