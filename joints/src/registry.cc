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

template <typename Factory>
std::vector<std::string> TypeNames(const std::map<std::string, Factory>& factories) {
  std::vector<std::string> names;
  names.reserve(factories.size());
  for (const auto& entry : factories) names.push_back(entry.first);  // std::map: already sorted
  return names;
}

// Joint and force-element types follow one naming rule and give the same messages.
template <typename Factory>
void AddFactory(std::map<std::string, Factory>* factories, const char* caller, const char* kind,
                bool vendor_prefix_required, std::string type, Factory factory) {
  if (type.empty()) {
    throw std::invalid_argument(fmt::format("{}: the {} type name is empty", caller, kind));
  }
  if (!factory) {
    throw std::invalid_argument(
        fmt::format("{}: {} type '{}': the factory is empty", caller, kind, type));
  }
  if (vendor_prefix_required && !HasVendorPrefix(type)) {
    throw std::invalid_argument(fmt::format(
        "{}: {} type '{}' registered by a plugin has no vendor prefix; plugin types must be named "
        "'vendor.name' (e.g. 'acme.gear'), which keeps plain names free for built-ins",
        caller, kind, type));
  }
  if (factories->count(type) != 0) {
    throw std::invalid_argument(
        fmt::format("{}: {} type '{}' is already registered", caller, kind, type));
  }
  factories->emplace(std::move(type), std::move(factory));
}

template <typename Factory, typename Spec>
auto CreateFrom(const std::map<std::string, Factory>& factories, const char* caller,
                const char* kind, const Spec& spec, const ModelBuilder& model) {
  // Messages start where the spec came from (a file and line), else with the caller.
  const std::string where = spec.source.empty() ? std::string(caller) : spec.source;
  const auto it = factories.find(spec.type);
  if (it == factories.end()) {
    std::string message = fmt::format(
        "{}: {} '{}': unknown {} type '{}'; registered types: {}", where, kind, spec.name, kind,
        spec.type,
        factories.empty() ? "(none)" : fmt::format("{}", fmt::join(TypeNames(factories), ", ")));
    // A near miss is most likely a typo; name it.
    const std::string* closest = nullptr;
    size_t best = 3;  // suggest only within two edits
    for (const auto& entry : factories) {
      const size_t distance = EditDistance(spec.type, entry.first);
      if (distance < best) {
        best = distance;
        closest = &entry.first;
      }
    }
    if (closest != nullptr) message += fmt::format(" (did you mean '{}'?)", *closest);
    throw ModelError(message);
  }
  auto made = it->second(spec, model);
  if (made == nullptr) {
    throw std::logic_error(fmt::format("{}: {} '{}': the factory of {} type '{}' returned null",
                                       where, kind, spec.name, kind, spec.type));
  }
  return made;
}

}  // namespace

JointRegistry::JointRegistry() = default;
JointRegistry::~JointRegistry() = default;
JointRegistry::JointRegistry(JointRegistry&&) noexcept = default;
JointRegistry& JointRegistry::operator=(JointRegistry&&) noexcept = default;

void JointRegistry::Register(std::string type, JointFactory factory) {
  AddFactory(&factories_, "JointRegistry::Register()", "joint", registering_plugin_,
             std::move(type), std::move(factory));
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
  return CreateFrom(factories_, "JointRegistry::Create()", "joint", spec, model);
}

std::vector<std::string> JointRegistry::types() const { return TypeNames(factories_); }

void JointRegistry::RegisterForceElement(std::string type, ForceElementFactory factory) {
  AddFactory(&force_factories_, "JointRegistry::RegisterForceElement()", "force element",
             /*vendor_prefix_required=*/true, std::move(type), std::move(factory));
}

bool JointRegistry::ContainsForceElement(const std::string& type) const {
  return force_factories_.count(type) != 0;
}

std::unique_ptr<ForceElement> JointRegistry::CreateForceElement(const ForceElementSpec& spec,
                                                                const ModelBuilder& model) const {
  return CreateFrom(force_factories_, "JointRegistry::CreateForceElement()", "force element", spec,
                    model);
}

std::vector<std::string> JointRegistry::force_element_types() const {
  return TypeNames(force_factories_);
}

}  // namespace orthodyn
