#pragma once

// Runs the `orthodyn` executable (built from io/cli) in a child process and collects its exit
// status, stdout and stderr, for the end-to-end tests of tests/cli.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/Core>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <string>
#include <vector>

#include "testing/read_text.h"
#include "testing/shared_robots.h"

namespace orthodyn::cli::testing {

inline const std::filesystem::path kExecutable = ORTHODYN_CLI_EXECUTABLE;
inline const std::filesystem::path& kRobots = ::orthodyn::testing::kSharedRobots;
inline const std::filesystem::path kBad = ORTHODYN_CLI_TEST_DIR "/bad";
inline const std::filesystem::path kData = ORTHODYN_CLI_TEST_DIR "/data";

struct Result {
  int status = -1;  ///< the exit status, or -1 if the process did not exit normally
  std::string out, err;
  /// stderr without its final line break, split into lines
  std::vector<std::string> err_lines() const {
    std::vector<std::string> lines;
    std::istringstream in(err);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    return lines;
  }
};

inline std::string ReadFile(const std::filesystem::path& path) {
  return orthodyn::testing::ReadText(path);
}

/// A CSV line's cells (no quoting in orthodyn's files); a trailing comma ends with an empty cell.
inline std::vector<std::string> CsvCells(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

inline std::vector<std::string> ReadLines(const std::filesystem::path& path) {
  std::vector<std::string> lines;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

/// A path in the test temporary directory unique to this test and process; removed first.
inline std::filesystem::path TempPath(const std::string& suffix) {
  const ::testing::TestInfo* test = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path path = std::filesystem::path(::testing::TempDir()) /
                                     ("orthodyn_cli_" + std::string(test->test_suite_name()) + "_" +
                                      test->name() + "_" + std::to_string(getpid()) + suffix);
  std::filesystem::remove(path);
  return path;
}

inline std::string ShellQuote(const std::string& s) {
  std::string q = "'";
  for (const char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

/// Runs `orthodyn args...` through /bin/sh, stdout and stderr to temporary files.
inline Result RunCli(const std::vector<std::string>& args) {
  const std::filesystem::path out = TempPath(".stdout"), err = TempPath(".stderr");
  std::string command = ShellQuote(kExecutable.string());
  for (const std::string& a : args) command += " " + ShellQuote(a);
  command += " >" + ShellQuote(out.string()) + " 2>" + ShellQuote(err.string()) + " </dev/null";
  const int raw = std::system(command.c_str());
  Result r;
  r.status = raw != -1 && WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = ReadFile(out);
  r.err = ReadFile(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}

/// "a b c" for a vector of numbers, %.17g.
template <typename Vector>
std::string Numbers(const Vector& x, const char* separator = " ") {
  std::string s;
  char buffer[32];
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    std::snprintf(buffer, sizeof buffer, "%.17g", x(i));
    s += (i > 0 ? separator : "") + std::string(buffer);
  }
  return s;
}

}  // namespace orthodyn::cli::testing
