#pragma once

// A file's whole text, for tests that read scenes, robots and outputs.

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace orthodyn::testing {

/// Empty when the file cannot be read.
inline std::string ReadText(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace orthodyn::testing
