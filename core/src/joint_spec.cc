#include "orthodyn/core/joint_spec.h"

#include <fmt/format.h>

#include "spec_attributes.h"

namespace orthodyn {

using JointAttributes = internal::SpecAttributes<JointSpec>;

std::string JointSpec::Label() const {
  const std::string named = fmt::format("joint '{}'", name);
  if (source.empty()) return named;
  // A URDF loader writes "robot.urdf: joint 'elbow'" already; do not say it twice.
  if (source.find(named) != std::string::npos) return source;
  return fmt::format("{}: {}", source, named);
}

bool JointSpec::HasAttribute(std::string_view key) const { return JointAttributes(*this).Has(key); }

std::string JointSpec::StringAttribute(std::string_view key) const {
  return JointAttributes(*this).Text(key);
}
std::string JointSpec::StringAttribute(std::string_view key, std::string_view fallback) const {
  return HasAttribute(key) ? StringAttribute(key) : std::string(fallback);
}

double JointSpec::DoubleAttribute(std::string_view key) const {
  return JointAttributes(*this).Double(key);
}
double JointSpec::DoubleAttribute(std::string_view key, double fallback) const {
  return HasAttribute(key) ? DoubleAttribute(key) : fallback;
}

int JointSpec::IntAttribute(std::string_view key) const { return JointAttributes(*this).Int(key); }
int JointSpec::IntAttribute(std::string_view key, int fallback) const {
  return HasAttribute(key) ? IntAttribute(key) : fallback;
}

Vec3 JointSpec::Vec3Attribute(std::string_view key) const {
  return JointAttributes(*this).Vector3(key);
}
Vec3 JointSpec::Vec3Attribute(std::string_view key, const Vec3& fallback) const {
  return HasAttribute(key) ? Vec3Attribute(key) : fallback;
}

}  // namespace orthodyn
