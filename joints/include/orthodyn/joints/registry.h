#pragma once

#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "orthodyn/core/force_element.h"
#include "orthodyn/core/force_element_spec.h"
#include "orthodyn/core/joint.h"
#include "orthodyn/export.h"

namespace orthodyn {

class ModelBuilder;

/// Builds a joint from its spec. `model` is the model being built (the bodies and joints added so
/// far), so that a joint can look others up by name: a coupling finds the joints it couples.
using JointFactory =
    std::function<std::unique_ptr<Joint>(const JointSpec& spec, const ModelBuilder& model)>;
/// A factory that needs nothing but the spec (most joints).
using SpecJointFactory = std::function<std::unique_ptr<Joint>(const JointSpec& spec)>;
/// Builds a plugin's force element from its spec, against the model being built (its bodies and
/// joints are there to look up and check).
using ForceElementFactory = std::function<std::unique_ptr<ForceElement>(
    const ForceElementSpec& spec, const ModelBuilder& model)>;

/// Maps joint type names to factories, and the force-element types that plugins add to theirs. An
/// object, not a global: tests and programs build the registries they need. The built-in joints
/// register exactly as user plugins do; the built-in force elements (gravity, springs, dampers,
/// efforts) are made directly and need no registry, so every force-element type here is a
/// plugin's, with a vendor prefix.
///
/// @code
///   JointRegistry registry = JointRegistry::WithBuiltins();
///   registry.LoadPlugin("./libacme_gear.so");
///   builder.AddJoint(registry.Create(spec, builder));   // spec.type = "acme.gear"
/// @endcode
class ORTHODYN_EXPORT JointRegistry {
 public:
  JointRegistry();
  ~JointRegistry();
  JointRegistry(JointRegistry&&) noexcept;
  JointRegistry& operator=(JointRegistry&&) noexcept;

  /// revolute, continuous (revolute without limits), prismatic, spherical, universal, cylindrical,
  /// planar, weld (alias fixed), distance, point_on_line, point_in_plane, coupling.
  static JointRegistry WithBuiltins();

  /// @throws std::invalid_argument if `type` is empty or already registered, if `factory` is
  ///   empty, or, for a type registered by a plugin, has no vendor prefix ("acme.gear"), which
  ///   keeps plain names free for built-ins.
  void Register(std::string type, JointFactory factory);
  void Register(std::string type, SpecJointFactory factory);
  bool Contains(const std::string& type) const;

  /// @throws ModelError naming spec.source and spec.name for an unknown type, listing the
  ///   registered ones (and the closest one, for a near miss); whatever the factory throws for a
  ///   bad spec; std::logic_error if the factory returns null.
  std::unique_ptr<Joint> Create(const JointSpec& spec, const ModelBuilder& model) const;
  /// The same against an empty model: for joints that look nothing up.
  std::unique_ptr<Joint> Create(const JointSpec& spec) const;

  /// Loads a plugin: dlopen(path, RTLD_NOW | RTLD_LOCAL), looks up the entry point
  /// `orthodyn_register_joints`, checks its interface version, and lets it register its joint
  /// and force-element types.
  /// The library is never unloaded, since joints created from it keep its code.
  /// Registration is all or nothing: if the plugin fails, the types it registered are removed.
  /// Loading the same plugin into a second registry works; into the same registry twice, it fails
  /// (its types are already registered). Entry-point protocol: orthodyn/joints/plugin.h.
  /// @throws PluginError naming the file and the problem: cannot be opened (with dlerror()), no
  ///   entry point, another interface version, or registration failed.
  void LoadPlugin(const std::filesystem::path& path);

  /// Sorted type names.
  std::vector<std::string> types() const;

  /// @name Force-element types
  /// A plugin's force elements (a drag, a motor model, a contact law): made by the scene's
  /// <force type="vendor.name"> element, or by code through CreateForceElement().
  ///@{
  /// @throws std::invalid_argument if `type` is empty, has no vendor prefix or is already
  ///   registered, or if `factory` is empty.
  void RegisterForceElement(std::string type, ForceElementFactory factory);
  bool ContainsForceElement(const std::string& type) const;
  /// @throws ModelError naming spec.source and spec.name for an unknown type, listing the
  ///   registered ones; whatever the factory throws for a bad spec; std::logic_error if the
  ///   factory returns null.
  std::unique_ptr<ForceElement> CreateForceElement(const ForceElementSpec& spec,
                                                   const ModelBuilder& model) const;
  /// Sorted force-element type names.
  std::vector<std::string> force_element_types() const;
  ///@}

 private:
  std::map<std::string, JointFactory> factories_;
  std::map<std::string, ForceElementFactory> force_factories_;
  bool registering_plugin_ = false;  // while a plugin's entry point runs: vendor prefix required
};

}  // namespace orthodyn
