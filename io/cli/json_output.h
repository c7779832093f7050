#pragma once

// The pieces of `orthodyn dynamics`' one-line JSON, for robots and scenes alike.

#include <fmt/format.h>

#include <Eigen/Core>
#include <iterator>
#include <string>
#include <vector>

namespace orthodyn::cli {

/// A JSON string: quotes and backslashes escaped, control characters as \u00XX, UTF-8 as is.
void AppendJsonString(std::string* out, const std::string& s);
/// ["a", "b"]
void AppendJsonStrings(std::string* out, const std::vector<std::string>& names);

/// [1.5, 2] with %.17g, so that the numbers read back exactly.
template <typename Vector>
void AppendJsonNumbers(std::string* out, const Vector& x) {
  out->push_back('[');
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    if (i > 0) *out += ", ";
    fmt::format_to(std::back_inserter(*out), "{:.17g}", x(i));
  }
  out->push_back(']');
}

}  // namespace orthodyn::cli
