#pragma once

/// @file
/// Writing a plugin: a shared library (CMake `MODULE`) that adds joint types, force-element types
/// or both to a JointRegistry when JointRegistry::LoadPlugin() opens it (examples/screw_plugin
/// adds a joint, examples/drag_plugin a force element with registry.RegisterForceElement).
///
/// @code
///   // acme_gear.cc, built as add_library(acme_gear MODULE acme_gear.cc) linking
///   orthodyn::orthodyn #include <orthodyn/joints/plugin.h>
///
///   ORTHODYN_JOINT_PLUGIN(registry) {
///     registry.Register("acme.gear", [](const orthodyn::JointSpec& spec) {
///       return std::make_unique<GearJoint>(spec);
///     });
///   }
/// @endcode
///
/// Compatibility. The interface is C++ (Eigen types and virtual functions), so a plugin must be
/// built with the same compiler family, standard library and orthodyn major version as the program
/// that loads it; LoadPlugin() checks ORTHODYN_PLUGIN_ABI_VERSION and refuses a plugin built
/// against another one. Build the plugin with hidden visibility (CMake: `CXX_VISIBILITY_PRESET
/// hidden`, `VISIBILITY_INLINES_HIDDEN ON`, as orthodyn's own targets are) so that it exports
/// exactly one symbol, `orthodyn_register_joints`.
///
/// Only one source file of a plugin may use ORTHODYN_JOINT_PLUGIN.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <exception>

#include "orthodyn/joints/registry.h"

/// The version of the C++ interface between orthodyn and its joint plugins. Bumped whenever
/// Joint's or ForceElement's virtual table (a virtual function added, removed, reordered or
/// re-typed), the layout of JointInput, JointSpec or ForceElementSpec changes — anything that makes
/// a plugin compiled against the old headers misbehave against the new library. Starts at 1.
#define ORTHODYN_PLUGIN_ABI_VERSION 2

/// The name of the one symbol a plugin exports (for dlsym and messages).
#define ORTHODYN_PLUGIN_ENTRY_POINT_NAME "orthodyn_register_joints"

namespace orthodyn {

/// ORTHODYN_PLUGIN_ABI_VERSION as a typed constant: what this orthodyn passes to a plugin.
inline constexpr std::uint32_t kPluginAbiVersion = ORTHODYN_PLUGIN_ABI_VERSION;

/// The entry point of a joint plugin:
/// `extern "C" int orthodyn_register_joints(JointRegistry* registry, std::uint32_t abi_version,
/// char* error, std::size_t error_size)`.
///
/// The handshake below is frozen: it does not change when ORTHODYN_PLUGIN_ABI_VERSION does, so
/// that any orthodyn can diagnose any plugin. The loader passes its own ORTHODYN_PLUGIN_ABI_VERSION
/// and a buffer for a message. The entry point returns
/// - 0 after registering its types;
/// - a positive value N if abi_version differs from the version N it was compiled against (it
///   registers nothing; versions start at 1, so N > 0);
/// - a negative value if registration failed (registry null, or registering threw); `error` then
///   holds the message, truncated to error_size − 1 characters and NUL-terminated.
/// Use ORTHODYN_JOINT_PLUGIN to define it rather than writing it by hand.
using PluginEntryPoint = int (*)(JointRegistry* registry, std::uint32_t abi_version, char* error,
                                 std::size_t error_size);

}  // namespace orthodyn

/// The attribute that exports the entry point from a plugin built with hidden visibility.
#if defined(_WIN32)
#define ORTHODYN_PLUGIN_EXPORT __declspec(dllexport)
#else
#define ORTHODYN_PLUGIN_EXPORT __attribute__((visibility("default")))
#endif

// The interface version the entry point was compiled against. Only orthodyn's own tests override
// it (with -DORTHODYN_INTERNAL_TEST_PLUGIN_ABI_VERSION=N) to build a plugin that must be refused;
// a real plugin never defines this.
#if defined(ORTHODYN_INTERNAL_TEST_PLUGIN_ABI_VERSION)
#define ORTHODYN_INTERNAL_PLUGIN_BUILT_ABI_VERSION ORTHODYN_INTERNAL_TEST_PLUGIN_ABI_VERSION
#else
#define ORTHODYN_INTERNAL_PLUGIN_BUILT_ABI_VERSION ORTHODYN_PLUGIN_ABI_VERSION
#endif

/// Defines the plugin entry point `orthodyn_register_joints` around the body that follows, in
/// which `registry` names the JointRegistry& to register types into. The entry point checks the
/// loader's interface version against the one the plugin was compiled with, catches whatever the
/// body throws, writes a message into the loader's buffer and returns non-zero on failure (see
/// PluginEntryPoint for the exact codes). The body has internal linkage; only the entry point is
/// exported.
#define ORTHODYN_JOINT_PLUGIN(registry)                                                      \
  static void orthodyn_internal_plugin_body(::orthodyn::JointRegistry& registry);            \
  extern "C" ORTHODYN_PLUGIN_EXPORT int orthodyn_register_joints(                            \
      ::orthodyn::JointRegistry* orthodyn_registry, std::uint32_t orthodyn_abi_version,      \
      char* orthodyn_error, std::size_t orthodyn_error_size) {                               \
    static_assert(ORTHODYN_INTERNAL_PLUGIN_BUILT_ABI_VERSION > 0,                            \
                  "plugin interface versions start at 1");                                   \
    const std::uint32_t orthodyn_built = ORTHODYN_INTERNAL_PLUGIN_BUILT_ABI_VERSION;         \
    const auto orthodyn_report = [&](const char* message) {                                  \
      if (orthodyn_error != nullptr && orthodyn_error_size > 0) {                            \
        std::snprintf(orthodyn_error, orthodyn_error_size, "%s", message);                   \
      }                                                                                      \
    };                                                                                       \
    if (orthodyn_abi_version != orthodyn_built) {                                            \
      char orthodyn_text[160];                                                               \
      std::snprintf(orthodyn_text, sizeof(orthodyn_text),                                    \
                    "plugin built against plugin interface version %lu, loader expects %lu", \
                    static_cast<unsigned long>(orthodyn_built),                              \
                    static_cast<unsigned long>(orthodyn_abi_version));                       \
      orthodyn_report(orthodyn_text);                                                        \
      return static_cast<int>(orthodyn_built);                                               \
    }                                                                                        \
    if (orthodyn_registry == nullptr) {                                                      \
      orthodyn_report("the registry is null");                                               \
      return -1;                                                                             \
    }                                                                                        \
    try {                                                                                    \
      orthodyn_internal_plugin_body(*orthodyn_registry);                                     \
    } catch (const std::exception& orthodyn_exception) {                                     \
      orthodyn_report(orthodyn_exception.what());                                            \
      return -1;                                                                             \
    } catch (...) {                                                                          \
      orthodyn_report("registration threw an exception that is not a std::exception");       \
      return -1;                                                                             \
    }                                                                                        \
    return 0;                                                                                \
  }                                                                                          \
  static void orthodyn_internal_plugin_body(::orthodyn::JointRegistry& registry)
