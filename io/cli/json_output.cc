#include "json_output.h"

namespace orthodyn::cli {

void AppendJsonString(std::string* out, const std::string& s) {
  out->push_back('"');
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out->push_back('\\');
      out->push_back(c);
    } else if (u < 0x20) {
      fmt::format_to(std::back_inserter(*out), "\\u{:04x}", static_cast<unsigned>(u));
    } else {
      out->push_back(c);  // UTF-8 passes through
    }
  }
  out->push_back('"');
}

void AppendJsonStrings(std::string* out, const std::vector<std::string>& names) {
  out->push_back('[');
  for (size_t k = 0; k < names.size(); ++k) {
    if (k > 0) *out += ", ";
    AppendJsonString(out, names[k]);
  }
  out->push_back(']');
}

}  // namespace orthodyn::cli
