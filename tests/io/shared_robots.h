#pragma once

// The shared robots (../shared/robots beside the repository) for the io tests: where they are,
// their text (whether they are there: testing/shared_robots.h).

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "orthodyn/joints/registry.h"
#include "testing/read_text.h"
#include "testing/shared_robots.h"

namespace orthodyn::testing {

/// Tests that read it start with ORTHODYN_REQUIRE_SHARED_ROBOTS() (testing/shared_robots.h).
inline const std::filesystem::path& kRobots = kSharedRobots;

/// Every .urdf in the folder, sorted.
inline std::vector<std::filesystem::path> RobotFiles() {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(kRobots)) {
    if (entry.path().extension() == ".urdf") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

inline const JointRegistry& BuiltinRegistry() {
  static const JointRegistry registry = JointRegistry::WithBuiltins();
  return registry;
}

}  // namespace orthodyn::testing
