#include "orthodyn/core/joint_spec.h"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <system_error>

#include "orthodyn/core/error.h"

namespace orthodyn {
namespace {

std::string_view Trimmed(std::string_view text) {
  const auto first = text.find_first_not_of(" \t\n\r");
  if (first == std::string_view::npos) return {};
  const auto last = text.find_last_not_of(" \t\n\r");
  return text.substr(first, last - first + 1);
}

[[noreturn]] void Bad(const JointSpec& spec, std::string_view key, std::string_view text,
                      std::string_view what) {
  throw ModelError(fmt::format("{}: attribute '{}' = '{}': {}", spec.Label(), key, text, what));
}

const std::string& Text(const JointSpec& spec, std::string_view key) {
  const auto it = spec.attributes.find(std::string(key));
  if (it == spec.attributes.end()) {
    throw ModelError(fmt::format("{}: missing attribute '{}'", spec.Label(), key));
  }
  return it->second;
}

// from_chars: the C locale's number syntax whatever the program's locale, and no partial parses.
template <typename T>
bool ParseWhole(std::string_view text, T* value) {
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, *value);
  return ec == std::errc() && ptr == end && !text.empty();
}

double ParseDouble(const JointSpec& spec, std::string_view key, std::string_view text) {
  double value = 0.0;
  if (!ParseWhole(Trimmed(text), &value)) Bad(spec, key, text, "not a number");
  if (!std::isfinite(value)) Bad(spec, key, text, "not finite");
  return value;
}

int ParseInt(const JointSpec& spec, std::string_view key, std::string_view text) {
  int value = 0;
  if (!ParseWhole(Trimmed(text), &value)) Bad(spec, key, text, "not an integer");
  return value;
}

Vec3 ParseVec3(const JointSpec& spec, std::string_view key, std::string_view text) {
  Vec3 v;
  std::string_view rest = Trimmed(text);
  for (int k = 0; k < 3; ++k) {
    const auto gap = rest.find_first_of(" \t\n\r");
    const std::string_view word = rest.substr(0, gap);
    if (word.empty()) Bad(spec, key, text, "expected three numbers");
    double value = 0.0;
    if (!ParseWhole(word, &value)) Bad(spec, key, text, fmt::format("'{}' is not a number", word));
    if (!std::isfinite(value)) Bad(spec, key, text, "not finite");
    v(k) = value;
    rest = gap == std::string_view::npos ? std::string_view{} : Trimmed(rest.substr(gap));
  }
  if (!rest.empty()) Bad(spec, key, text, "expected three numbers");
  return v;
}

}  // namespace

std::string JointSpec::Label() const {
  const std::string named = fmt::format("joint '{}'", name);
  if (source.empty()) return named;
  // A URDF loader writes "robot.urdf: joint 'elbow'" already; do not say it twice.
  if (source.find(named) != std::string::npos) return source;
  return fmt::format("{}: {}", source, named);
}

bool JointSpec::HasAttribute(std::string_view key) const {
  return attributes.count(std::string(key)) != 0;
}

std::string JointSpec::StringAttribute(std::string_view key) const { return Text(*this, key); }
std::string JointSpec::StringAttribute(std::string_view key, std::string_view fallback) const {
  return HasAttribute(key) ? Text(*this, key) : std::string(fallback);
}

double JointSpec::DoubleAttribute(std::string_view key) const {
  return ParseDouble(*this, key, Text(*this, key));
}
double JointSpec::DoubleAttribute(std::string_view key, double fallback) const {
  return HasAttribute(key) ? DoubleAttribute(key) : fallback;
}

int JointSpec::IntAttribute(std::string_view key) const {
  return ParseInt(*this, key, Text(*this, key));
}
int JointSpec::IntAttribute(std::string_view key, int fallback) const {
  return HasAttribute(key) ? IntAttribute(key) : fallback;
}

Vec3 JointSpec::Vec3Attribute(std::string_view key) const {
  return ParseVec3(*this, key, Text(*this, key));
}
Vec3 JointSpec::Vec3Attribute(std::string_view key, const Vec3& fallback) const {
  return HasAttribute(key) ? Vec3Attribute(key) : fallback;
}

}  // namespace orthodyn
