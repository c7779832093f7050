#include "orthodyn/joints/registry.h"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>
#include <utility>
#include <vector>

#include "orthodyn/core/error.h"
#include "orthodyn/core/model.h"

namespace orthodyn {
namespace {

// "vendor.name": a non-empty vendor, a dot, a non-empty name. Plain names stay free for built-ins.
bool HasVendorPrefix(const std::string& type) {
  const size_t dot = type.find('.');
  return dot != std::string::npos && dot > 0 && dot + 1 < type.size();
}

// Levenshtein distance, for the "did you mean" hint of an unknown type (names are short).
size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t substitute = diagonal + (a[i - 1] == b[j - 1] ? 0 : 1);
      diagonal = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, substitute});
    }
  }
  return row[b.size()];
}

}  // namespace

JointRegistry::JointRegistry() = default;
JointRegistry::~JointRegistry() = default;
JointRegistry::JointRegistry(JointRegistry&&) noexcept = default;
JointRegistry& JointRegistry::operator=(JointRegistry&&) noexcept = default;

void JointRegistry::Register(std::string type, JointFactory factory) {
  if (type.empty()) {
    throw std::invalid_argument("JointRegistry::Register(): the joint type name is empty");
  }
  if (!factory) {
    throw std::invalid_argument(
        fmt::format("JointRegistry::Register(): joint type '{}': the factory is empty", type));
  }
  if (registering_plugin_ && !HasVendorPrefix(type)) {
    throw std::invalid_argument(fmt::format(
        "JointRegistry::Register(): joint type '{}' registered by a plugin has no vendor prefix; "
        "plugin types must be named 'vendor.name' (e.g. 'acme.gear'), which keeps plain names "
        "free for built-in joints",
        type));
  }
  if (factories_.count(type) != 0) {
    throw std::invalid_argument(
        fmt::format("JointRegistry::Register(): joint type '{}' is already registered", type));
  }
  factories_.emplace(std::move(type), std::move(factory));
}

void JointRegistry::Register(std::string type, SpecJointFactory factory) {
  JointFactory adapted;
  if (factory) {
    adapted = [factory = std::move(factory)](const JointSpec& spec, const ModelBuilder&) {
      return factory(spec);
    };
  }
  Register(std::move(type), std::move(adapted));
}

bool JointRegistry::Contains(const std::string& type) const { return factories_.count(type) != 0; }

std::unique_ptr<Joint> JointRegistry::Create(const JointSpec& spec) const {
  const ModelBuilder empty;
  return Create(spec, empty);
}

std::unique_ptr<Joint> JointRegistry::Create(const JointSpec& spec,
                                             const ModelBuilder& model) const {
  // Messages start where the spec came from (a file and line), else with this function.
  const std::string where = spec.source.empty() ? "JointRegistry::Create()" : spec.source;
  const auto it = factories_.find(spec.type);
  if (it == factories_.end()) {
    std::string message = fmt::format(
        "{}: joint '{}': unknown joint type '{}'; registered types: {}", where, spec.name,
        spec.type, factories_.empty() ? "(none)" : fmt::format("{}", fmt::join(types(), ", ")));
    // A near miss is most likely a typo; name it.
    const std::string* closest = nullptr;
    size_t best = 3;  // suggest only within two edits
    for (const auto& [type, factory] : factories_) {
      const size_t distance = EditDistance(spec.type, type);
      if (distance < best) {
        best = distance;
        closest = &type;
      }
    }
    if (closest != nullptr) message += fmt::format(" (did you mean '{}'?)", *closest);
    throw ModelError(message);
  }
  std::unique_ptr<Joint> joint = it->second(spec, model);
  if (joint == nullptr) {
    throw std::logic_error(
        fmt::format("{}: joint '{}': the factory of joint type '{}' returned null", where,
                    spec.name, spec.type));
  }
  return joint;
}

std::vector<std::string> JointRegistry::types() const {
  std::vector<std::string> names;
  names.reserve(factories_.size());
  for (const auto& entry : factories_) names.push_back(entry.first);  // std::map: already sorted
  return names;
}

}  // namespace orthodyn
