// JointRegistry::LoadPlugin: dlopen / dlsym / the versioned entry point of
// orthodyn/joints/plugin.h.

#include <dlfcn.h>
#include <fmt/format.h>

#include <array>
#include <exception>
#include <string>
#include <utility>

#include "orthodyn/core/error.h"
#include "orthodyn/joints/plugin.h"
#include "orthodyn/joints/registry.h"

namespace orthodyn {
namespace {

// The latest dlerror() text, or a fallback (dlerror() returns null when nothing failed).
std::string LastDlError(const char* fallback) {
  const char* text = dlerror();
  return text != nullptr ? std::string(text) : std::string(fallback);
}

// Sets a flag for the lifetime of the scope and restores it however the scope is left (a plugin
// may itself load another plugin).
class FlagScope {
 public:
  explicit FlagScope(bool* flag) : flag_(flag), previous_(*flag) { *flag_ = true; }
  ~FlagScope() { *flag_ = previous_; }
  FlagScope(const FlagScope&) = delete;
  FlagScope& operator=(const FlagScope&) = delete;

 private:
  bool* flag_;
  bool previous_;
};

}  // namespace

void JointRegistry::LoadPlugin(const std::filesystem::path& path) {
  const std::string file = path.string();
  // RTLD_NOW: an unresolved symbol fails here, with a message, rather than at the first call.
  // RTLD_LOCAL: the plugin's symbols do not leak into the next plugin's lookups.
  // The handle is never closed: joints created from the plugin keep pointers to its code.
  void* handle = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    throw PluginError(fmt::format("JointRegistry::LoadPlugin(): '{}': cannot open the plugin: {}",
                                  file, LastDlError("dlopen failed")));
  }
  dlerror();  // clear, so that the dlerror() below belongs to this dlsym
  void* symbol = dlsym(handle, ORTHODYN_PLUGIN_ENTRY_POINT_NAME);
  if (symbol == nullptr) {
    throw PluginError(fmt::format(
        "JointRegistry::LoadPlugin(): '{}': no entry point " ORTHODYN_PLUGIN_ENTRY_POINT_NAME
        " (is it an orthodyn joint plugin? define the entry point with ORTHODYN_JOINT_PLUGIN "
        "from <orthodyn/joints/plugin.h>): {}",
        file, LastDlError("symbol not found")));
  }
  // POSIX guarantees that a data pointer from dlsym converts to a function pointer.
  PluginEntryPoint entry = reinterpret_cast<PluginEntryPoint>(symbol);

  // Registration is all or nothing: if the plugin fails half way, the types it registered before
  // failing are removed again.
  std::map<std::string, JointFactory> saved = factories_;
  std::map<std::string, ForceElementFactory> saved_forces = force_factories_;
  const auto restore = [&] {
    factories_ = std::move(saved);
    force_factories_ = std::move(saved_forces);
  };
  std::array<char, 1024> error{};
  int status = 0;
  try {
    FlagScope plugin_scope(&registering_plugin_);
    status = entry(this, kPluginAbiVersion, error.data(), error.size());
  } catch (const std::exception& e) {
    // Only a hand-written entry point lets an exception out; ORTHODYN_JOINT_PLUGIN catches them.
    restore();
    throw PluginError(
        fmt::format("JointRegistry::LoadPlugin(): '{}': registration failed: {}", file, e.what()));
  }
  error.back() = '\0';
  if (status == 0) return;
  restore();
  if (status > 0) {
    throw PluginError(fmt::format(
        "JointRegistry::LoadPlugin(): '{}': built against plugin interface version {}, this "
        "orthodyn expects {}; rebuild the plugin against this orthodyn's headers",
        file, status, kPluginAbiVersion));
  }
  throw PluginError(fmt::format("JointRegistry::LoadPlugin(): '{}': registration failed: {}", file,
                                error[0] != '\0' ? error.data() : "(no message)"));
}

}  // namespace orthodyn
