// `teleassist sweep` on huge and broken sweep files, run as a user would (the built program): a
// sweep above the trial limit is refused at once naming its count, `--dry-run` streams the list,
// and errors are placed where the value was written (the sweep file's set: key, the base config).
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "teleassist/core/atomic_file.hpp"
#include "testing.hpp"

namespace teleassist {
namespace {

namespace fs = std::filesystem;
using testing::RunShell;
using testing::ShellQuote;
using testing::ShellResult;

/// The program under `timeout`: a sweep that expands without bound fails the test instead of
/// hanging it.
ShellResult RunCli(const std::vector<std::string>& args) {
  std::string command = "timeout 120 " + ShellQuote(TELEASSIST_PROGRAM);
  for (const std::string& a : args) command.append(" ").append(ShellQuote(a));
  return RunShell(command);
}

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

constexpr const char* kTen = "[0, 1, 2, 3, 4, 5, 6, 7, 8, 9]";

/// A sweep folder: `base.yaml` (a 0.1 s target trial) and `sweep.yaml` with `text`.
fs::path WriteSweep(const std::string& label, const std::string& text,
                    const std::string& base_extra = "") {
  const fs::path dir = testing::MakeTempDir(label);
  core::WriteFileAtomically(dir / "base.yaml",
                            "name: b\ntime_limit_s: 0.1\ntask: {kind: target}\n" + base_extra);
  core::WriteFileAtomically(dir / "sweep.yaml", text);
  return dir / "sweep.yaml";
}

int Lines(const std::string& text) {
  std::istringstream in(text);
  int n = 0;
  for (std::string line; std::getline(in, line);) ++n;
  return n;
}

TEST(SweepLimitsCli, AHugeSweepIsRefusedAtOnceNamingItsCount) {
  // 10^7 trials: before, --dry-run expanded (and held) every one, for minutes
  std::string text = "base: base.yaml\ngrid:\n";
  for (const char* key : {"seed", "uplink.delay_s", "downlink.delay_s", "linger_s",
                          "uplink.jitter_s", "downlink.jitter_s"}) {
    text += std::string("  ") + key + ": " + kTen + "\n";
  }
  text += "  control.lqr_r: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]\n";
  const fs::path file = WriteSweep("sweep_huge", text);
  for (const char* dry : {"--dry-run", "--quiet"}) {
    const ShellResult r =
        RunCli({"sweep", file.string(), dry, "--out", (file.parent_path() / "out").string()});
    EXPECT_EQ(r.code, 65) << r.err;
    EXPECT_TRUE(Contains(r.err,
                         "sweep.yaml:3:3: the sweep has 10000000 trials (10 x 10 x 10 x 10 x "
                         "10 x 10 x 10), above the limit of 100000"))
        << r.err;
    EXPECT_EQ(r.out, "");
    EXPECT_FALSE(fs::exists(file.parent_path() / "out"));
  }
  // random samples too
  const fs::path random =
      WriteSweep("sweep_random_huge",
                 "base: base.yaml\nrandom: {samples: 1000000000, uniform: {linger_s: [0, 1]}}\n");
  const ShellResult r = RunCli({"sweep", random.string(), "--dry-run"});
  EXPECT_EQ(r.code, 65) << r.err;
  EXPECT_TRUE(Contains(r.err, "the sweep has 1000000000 trials")) << r.err;
}

TEST(SweepLimitsCli, DryRunStreamsTheListAndTheLimitIsConfigurable) {
  // 3000 trials (the limit raised in the file), listed, a third of them in shard 2/3
  const fs::path file = WriteSweep(
      "sweep_stream",
      "name: stream\nbase: base.yaml\nmax_trials: 5000\ngrid:\n  seed: " + std::string(kTen) +
          "\n  linger_s: " + kTen + "\n  uplink.delay_s: " + kTen +
          "\n  downlink.delay_s: [0, 0.01, 0.02]\n");
  ShellResult r = RunCli({"sweep", file.string(), "--dry-run", "--shard", "2/3", "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(Lines(r.out), 1000 + 1);
  EXPECT_TRUE(Contains(r.out, "sweep stream: 3000 trials, 1000 in shard 2/3 (dry run")) << r.out;
  EXPECT_TRUE(Contains(r.out, "\n2998 ")) << "the last trial of shard 2/3";
  // --max-trials overrides the file, both ways
  r = RunCli({"sweep", file.string(), "--dry-run", "--max-trials", "2999"});
  EXPECT_EQ(r.code, 65) << r.err;
  EXPECT_TRUE(Contains(r.err,
                       "the sweep has 3000 trials (10 x 10 x 10 x 3), above the limit of "
                       "2999"))
      << r.err;
  const fs::path small = WriteSweep("sweep_small",
                                    "base: base.yaml\nmax_trials: 2\ngrid:\n"
                                    "  seed: [1, 2, 3]\n");
  EXPECT_EQ(RunCli({"sweep", small.string(), "--dry-run"}).code, 65);
  EXPECT_EQ(RunCli({"sweep", small.string(), "--dry-run", "--max-trials", "3"}).code, 0);
  r = RunCli({"sweep", small.string(), "--dry-run", "--max-trials", "0"});
  EXPECT_EQ(r.code, 64) << r.err;
}

TEST(SweepLimitsCli, ErrorsArePlacedWhereTheValueWasWritten) {
  // an unknown key in set: (was "trial 0 (, base ...)" with no place)
  fs::path file = WriteSweep("sweep_set_key", "base: base.yaml\nset:\n  control.lqr: 4\n");
  ShellResult r = RunCli({"sweep", file.string(), "--dry-run"});
  EXPECT_EQ(r.code, 65) << r.err;
  EXPECT_TRUE(Contains(r.err,
                       "sweep.yaml:3:16: trial 0 (base base.yaml): unknown key "
                       "'control.lqr'"))
      << r.err;
  // an error inside the base config: at the base's line:column (was the sweep file's)
  file = WriteSweep("sweep_base_error", "base: base.yaml\ngrid:\n  seed: [1, 2]\n",
                    "uplink: {delay_s: 0.1, loss: 2}\n");
  r = RunCli({"sweep", file.string(), "--dry-run"});
  EXPECT_EQ(r.code, 65) << r.err;
  EXPECT_TRUE(Contains(r.err, "base.yaml:4:30: uplink.loss: ")) << r.err;
  EXPECT_TRUE(Contains(r.err, "(trial 0 of sweep " + file.string() + ": seed=1)")) << r.err;
  // a duplicate key or bad UTF-8 in either file
  file = WriteSweep("sweep_dup", "base: base.yaml\ngrid:\n  seed: [1]\n  seed: [2]\n");
  r = RunCli({"sweep", file.string(), "--dry-run"});
  EXPECT_EQ(r.code, 65) << r.err;
  EXPECT_TRUE(Contains(r.err, "sweep.yaml:4:3: key 'grid.seed' appears twice, at 3:3 and 4:3"))
      << r.err;
  file = WriteSweep("sweep_base_utf8", "base: base.yaml\n", "operator: {kind: \"scr\xe9pted\"}\n");
  r = RunCli({"sweep", file.string(), "--dry-run"});
  EXPECT_EQ(r.code, 65) << r.err;
  EXPECT_TRUE(Contains(r.err, "base.yaml:4:18: operator.kind: not valid UTF-8")) << r.err;
}

}  // namespace
}  // namespace teleassist
