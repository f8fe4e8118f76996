#pragma once
/// @file
/// Shared test helpers: matrix comparison that prints both matrices, paths to the source tree and
/// to the shared data, and a skip for tests that need the real demonstrations.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <filesystem>
#include <string>

namespace teleassist::testing {

/// Passes when every |a - b| <= tolerance; otherwise prints both matrices and the worst entry.
::testing::AssertionResult CompareMatrices(const Eigen::Ref<const Eigen::MatrixXd>& a,
                                           const Eigen::Ref<const Eigen::MatrixXd>& b,
                                           double tolerance);

/// The project's source folder (models/, scenes/, tests/data/).
std::filesystem::path SourceDir();
/// `../shared/data/baxter_valve` beside the project (TELEASSIST_SHARED_DIR at configure time).
std::filesystem::path ValveDataDir();
/// A fresh empty folder under the system temp dir, removed by nobody (tests may inspect it).
std::filesystem::path MakeTempDir(const std::string& label);

/// What a shell command line printed and its exit code (−1 when it did not exit normally).
struct ShellResult {
  int code = -1;
  std::string out, err;
};
/// `s` in single quotes for /bin/sh (embedded quotes escaped).
std::string ShellQuote(const std::string& s);
/// Runs a command line through std::system, capturing stdout and stderr through files in a
/// temp folder (one per process: not for concurrent calls).
ShellResult RunShell(const std::string& command_line);

}  // namespace teleassist::testing

/// Skips the current test, saying why, when the real valve demonstrations are absent.
#define TELEASSIST_REQUIRE_VALVE_DATA()                                                   \
  do {                                                                                    \
    if (!std::filesystem::exists(::teleassist::testing::ValveDataDir() / "frames.csv")) { \
      GTEST_SKIP() << "the real valve demonstrations are not at "                         \
                   << ::teleassist::testing::ValveDataDir()                               \
                   << " (they live in ../shared, which this checkout does not have)";     \
    }                                                                                     \
  } while (false)
