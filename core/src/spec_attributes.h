#pragma once

// The typed attributes of JointSpec and ForceElementSpec, written once: both keep their plugin
// parameters as text and name themselves by Label() in every message.

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <map>
#include <string>
#include <string_view>
#include <system_error>

#include "orthodyn/core/error.h"
#include "orthodyn/core/types.h"

namespace orthodyn::internal {

inline std::string_view Trimmed(std::string_view text) {
  const auto first = text.find_first_not_of(" \t\n\r");
  if (first == std::string_view::npos) return {};
  const auto last = text.find_last_not_of(" \t\n\r");
  return text.substr(first, last - first + 1);
}

// from_chars: the C locale's number syntax whatever the program's locale, and no partial parses.
template <typename T>
bool ParseWhole(std::string_view text, T* value) {
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, *value);
  return ec == std::errc() && ptr == end && !text.empty();
}

template <typename Spec>
class SpecAttributes {
 public:
  explicit SpecAttributes(const Spec& spec) : spec_(spec) {}

  bool Has(std::string_view key) const { return spec_.attributes.count(std::string(key)) != 0; }

  const std::string& Text(std::string_view key) const {
    const auto it = spec_.attributes.find(std::string(key));
    if (it == spec_.attributes.end()) {
      throw ModelError(fmt::format("{}: missing attribute '{}'", spec_.Label(), key));
    }
    return it->second;
  }

  double Double(std::string_view key) const {
    const std::string& text = Text(key);
    double value = 0.0;
    if (!ParseWhole(Trimmed(text), &value)) Bad(key, text, "not a number");
    if (!std::isfinite(value)) Bad(key, text, "not finite");
    return value;
  }

  int Int(std::string_view key) const {
    const std::string& text = Text(key);
    int value = 0;
    if (!ParseWhole(Trimmed(text), &value)) Bad(key, text, "not an integer");
    return value;
  }

  Vec3 Vector3(std::string_view key) const {
    const std::string& text = Text(key);
    Vec3 v;
    std::string_view rest = Trimmed(text);
    for (int k = 0; k < 3; ++k) {
      const auto gap = rest.find_first_of(" \t\n\r");
      const std::string_view word = rest.substr(0, gap);
      if (word.empty()) Bad(key, text, "expected three numbers");
      double value = 0.0;
      if (!ParseWhole(word, &value)) Bad(key, text, fmt::format("'{}' is not a number", word));
      if (!std::isfinite(value)) Bad(key, text, "not finite");
      v(k) = value;
      rest = gap == std::string_view::npos ? std::string_view{} : Trimmed(rest.substr(gap));
    }
    if (!rest.empty()) Bad(key, text, "expected three numbers");
    return v;
  }

 private:
  [[noreturn]] void Bad(std::string_view key, std::string_view text, std::string_view what) const {
    throw ModelError(fmt::format("{}: attribute '{}' = '{}': {}", spec_.Label(), key, text, what));
  }

  const Spec& spec_;
};

}  // namespace orthodyn::internal
