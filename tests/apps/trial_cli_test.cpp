// `teleassist trial` on bad input, run as a user would (the built program): text that is not
// UTF-8 and duplicate keys are refused before anything runs or is written, a bad --seed is a usage
// error, and every config.yaml a trial or a sweep writes reruns to the same trial.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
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

ShellResult RunCli(const std::vector<std::string>& args) {
  std::string command = ShellQuote(TELEASSIST_PROGRAM);
  for (const std::string& a : args) command.append(" ").append(ShellQuote(a));
  return RunShell(command);
}

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

/// A 0.1 s direct-control trial of the target task (no model needed).
constexpr const char* kShortTrial = "name: short\ntime_limit_s: 0.1\ntask: {kind: target}\n";

fs::path WriteConfig(const fs::path& dir, const std::string& name, const std::string& text) {
  core::WriteFileAtomically(dir / name, text);
  return dir / name;
}

TEST(TrialCli, TextThatIsNotUtf8Exits65BeforeRunningAndLeavesNoFolder) {
  // before the check, this ran the whole trial and then failed writing metrics.json (exit 70),
  // leaving the output folder behind
  const fs::path dir = testing::MakeTempDir("trial_utf8");
  const fs::path config = WriteConfig(dir, "u.yaml",
                                      "time_limit_s: 0.1\ntask: {kind: target}\nname: \"ab\xff"
                                      "cd\"\n");
  const ShellResult r = RunCli({"trial", config.string(), "--out", (dir / "out").string()});
  EXPECT_EQ(r.code, 65) << r.err;
  EXPECT_TRUE(Contains(r.err, "u.yaml:3:7: name: not valid UTF-8 (byte 0xff at offset 2")) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out")) << "a refused config left an output folder";
}

TEST(TrialCli, DuplicateKeysExit65NamingBothPlaces) {
  const fs::path dir = testing::MakeTempDir("trial_dup");
  const fs::path config = WriteConfig(
      dir, "t.yaml", std::string(kShortTrial) + "uplink:\n  delay_s: 0.5\n  delay_s: 0.25\n");
  const ShellResult r = RunCli({"trial", config.string(), "--out", (dir / "out").string()});
  EXPECT_EQ(r.code, 65) << r.err;
  EXPECT_TRUE(Contains(r.err, "t.yaml:6:3: key 'uplink.delay_s' appears twice, at 5:3 and 6:3"))
      << r.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(TrialCli, ASeedThatIsNotAnUnsigned64BitIntegerIsAUsageError) {
  const fs::path dir = testing::MakeTempDir("trial_seed");
  const fs::path config = WriteConfig(dir, "t.yaml", kShortTrial);
  for (const char* bad : {"-5", "-0", "+5", "1.5", "7x", "18446744073709551616", " 5"}) {
    const ShellResult r =
        RunCli({"trial", config.string(), "--seed", bad, "--out", (dir / "out").string()});
    EXPECT_EQ(r.code, 64) << bad << ": " << r.err;
    EXPECT_TRUE(Contains(
        r.err, "--seed '" + std::string(bad) + "' is not an integer 0..18446744073709551615"))
        << r.err;
    EXPECT_FALSE(fs::exists(dir / "out")) << bad;
  }
}

TEST(TrialCli, AModelOfTheWrongTaskIsAnErrorAtItsKeysLineAndColumn) {
  const fs::path dir = testing::MakeTempDir("trial_wrong_task");
  const std::string models = (testing::SourceDir() / "models/tp_hsmm").string();
  const fs::path config =
      WriteConfig(dir, "t.yaml",
                  "time_limit_s: 0.1\ntask: {kind: valve}\nassistance:\n  mode: sc\n  models:\n"
                  "    - {task: valve, model: " +
                      models + "/target.json}\n");
  const ShellResult r = RunCli({"trial", config.string(), "--out", (dir / "out").string()});
  EXPECT_EQ(r.code, 65) << r.err;
  EXPECT_TRUE(Contains(r.err, "t.yaml:6:28: assistance.models[0].model: " + models +
                                  "/target.json: task frame 0 is 'target', which the valve task does not "
                                  "have (its frames: handle_initial, handle, open)"))
      << r.err;
}

/// The trial in `out` and its rerun from `out/config.yaml` are the same trial.
void ExpectRerunsIdentically(const fs::path& out, const fs::path& rerun) {
  const ShellResult r =
      RunCli({"trial", (out / "config.yaml").string(), "--out", rerun.string(), "--quiet"});
  ASSERT_EQ(r.code, 0) << out << "/config.yaml does not rerun:\n" << r.err;
  EXPECT_EQ(core::ReadFile(rerun / "config.yaml"), core::ReadFile(out / "config.yaml"));
  EXPECT_EQ(core::ReadFile(rerun / "trajectory.csv"), core::ReadFile(out / "trajectory.csv"));
  EXPECT_EQ(core::ReadFile(rerun / "events.csv"), core::ReadFile(out / "events.csv"));
}

TEST(TrialCli, EveryWrittenConfigReruns) {
  const fs::path dir = testing::MakeTempDir("trial_rerun");
  const fs::path config = WriteConfig(dir, "t.yaml", kShortTrial);
  // seeds beyond 32 bits, up to the largest: config.yaml keeps them and reads them back
  for (const char* seed : {"0", "4000000000", "18446744073709551615"}) {
    const fs::path out = dir / (std::string("seed_") + seed);
    const ShellResult r =
        RunCli({"trial", config.string(), "--seed", seed, "--out", out.string(), "--quiet"});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(
        Contains(core::ReadFile(out / "config.yaml"), std::string("\nseed: ") + seed + "\n"));
    ExpectRerunsIdentically(out, dir / (std::string("rerun_") + seed));
  }
  // the configs a sweep writes (configs/ID.yaml, and ID/config.yaml of every trial)
  WriteConfig(dir, "sweep.yaml",
              "name: reruns\nbase: t.yaml\ngrid:\n  seed: [3, 18446744073709551615]\n"
              "  uplink.delay_s: [0, 0.05]\n");
  const fs::path sweep_out = dir / "sweep";
  const ShellResult s = RunCli(
      {"sweep", (dir / "sweep.yaml").string(), "--out", sweep_out.string(), "-j", "2", "--quiet"});
  ASSERT_EQ(s.code, 0) << s.err;
  int trials = 0;
  for (const fs::directory_entry& e : fs::directory_iterator(sweep_out / "configs")) {
    const std::string id = e.path().stem().string();
    EXPECT_EQ(core::ReadFile(e.path()), core::ReadFile(sweep_out / id / "config.yaml")) << id;
    ExpectRerunsIdentically(sweep_out / id, dir / ("rerun_" + id));
    ++trials;
  }
  EXPECT_EQ(trials, 4);
}

}  // namespace
}  // namespace teleassist
