#include "orthodyn/core/force_element_spec.h"

#include <fmt/format.h>

#include "spec_attributes.h"

namespace orthodyn {

using ForceAttributes = internal::SpecAttributes<ForceElementSpec>;

std::string ForceElementSpec::Label() const {
  const std::string named = fmt::format("force element '{}'", name);
  return source.empty() ? named : fmt::format("{}: {}", source, named);
}

bool ForceElementSpec::HasAttribute(std::string_view key) const {
  return ForceAttributes(*this).Has(key);
}

std::string ForceElementSpec::StringAttribute(std::string_view key) const {
  return ForceAttributes(*this).Text(key);
}
std::string ForceElementSpec::StringAttribute(std::string_view key,
                                              std::string_view fallback) const {
  return HasAttribute(key) ? StringAttribute(key) : std::string(fallback);
}

double ForceElementSpec::DoubleAttribute(std::string_view key) const {
  return ForceAttributes(*this).Double(key);
}
double ForceElementSpec::DoubleAttribute(std::string_view key, double fallback) const {
  return HasAttribute(key) ? DoubleAttribute(key) : fallback;
}

int ForceElementSpec::IntAttribute(std::string_view key) const {
  return ForceAttributes(*this).Int(key);
}
int ForceElementSpec::IntAttribute(std::string_view key, int fallback) const {
  return HasAttribute(key) ? IntAttribute(key) : fallback;
}

Vec3 ForceElementSpec::Vec3Attribute(std::string_view key) const {
  return ForceAttributes(*this).Vector3(key);
}
Vec3 ForceElementSpec::Vec3Attribute(std::string_view key, const Vec3& fallback) const {
  return HasAttribute(key) ? Vec3Attribute(key) : fallback;
}

}  // namespace orthodyn
