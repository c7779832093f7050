#pragma once

// The shared robots (../shared/robots beside the repository; the test executables get the path as
// ORTHODYN_SHARED_ROBOTS_DIR). A test that needs them starts with ORTHODYN_REQUIRE_SHARED_ROBOTS():
// on a developer's machine without the folder it skips with the reason; under CI (the environment
// variable CI set, as CI services do) it fails, since there a missing folder is a broken checkout
// and a skip would pass the run without testing the robots at all.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

namespace orthodyn::testing {

inline const std::filesystem::path kSharedRobots = ORTHODYN_SHARED_ROBOTS_DIR;

inline bool HaveSharedRobots() { return std::filesystem::is_directory(kSharedRobots); }

inline bool UnderCi() {
  const char* ci = std::getenv("CI");
  return ci != nullptr && *ci != '\0';
}

}  // namespace orthodyn::testing

/// Returns from the test (or SetUp) unless the shared robots are there: GTEST_FAIL under CI,
/// GTEST_SKIP otherwise, either way naming the folder.
#define ORTHODYN_REQUIRE_SHARED_ROBOTS()                                                          \
  do {                                                                                            \
    if (!::orthodyn::testing::HaveSharedRobots()) {                                               \
      if (::orthodyn::testing::UnderCi()) {                                                       \
        GTEST_FAIL() << "the shared robots are not at " << ::orthodyn::testing::kSharedRobots     \
                     << " (../shared/robots beside the repository), and CI is set";               \
      }                                                                                           \
      GTEST_SKIP() << "the shared robots are not at " << ::orthodyn::testing::kSharedRobots       \
                   << " (../shared/robots beside the repository; set CI to make this a failure)"; \
    }                                                                                             \
  } while (false)
