// `teleassist trial` run as a user would: `--set key=value` (issue 22) with a sweep's key paths
// and validation, its errors naming the setting; the written config.yaml carries the settings and
// reruns the trial; and `--out` holds a folder only when the trial has a result (issue 21 item 8).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "teleassist/core/atomic_file.hpp"
#include "testing.hpp"

namespace teleassist {
namespace {

namespace fs = std::filesystem;

testing::ShellResult Trial(const std::vector<std::string>& args) {
  std::string command = testing::ShellQuote(TELEASSIST_PROGRAM) + " trial";
  for (const std::string& a : args) command.append(" ").append(testing::ShellQuote(a));
  return testing::RunShell(command);
}

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

fs::path Base() { return testing::SourceDir() / "tests" / "sweep" / "data" / "base_target.yaml"; }

std::vector<std::string> Entries(const fs::path& dir) {
  std::vector<std::string> names;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    names.push_back(e.path().filename().string());
  }
  return names;
}

TEST(TrialSetCli, SetOverridesTheConfigAndTheWrittenConfigReruns) {
  const fs::path dir = testing::MakeTempDir("trial_set");
  testing::ShellResult r = Trial(
      {Base().string(), "--set", "time_limit_s=0.5", "--set", "uplink.delay_s+downlink.delay_s=0.1",
       "--set", "log={period_s: 0.05, columns: [ee_*]}", "--out", (dir / "a").string(), "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string config = core::ReadFile(dir / "a" / "config.yaml");
  EXPECT_TRUE(Contains(config, "time_limit_s: 0.5\n")) << config;
  EXPECT_TRUE(Contains(config, "uplink:\n  delay_s: 0.1\n")) << config;
  EXPECT_TRUE(Contains(config, "downlink:\n  delay_s: 0.1\n")) << config;
  EXPECT_TRUE(Contains(config, "log:\n  period_s: 0.05\n  columns: [\"ee_*\"]\n")) << config;
  const std::string trajectory = core::ReadFile(dir / "a" / "trajectory.csv");
  EXPECT_EQ(trajectory.substr(0, trajectory.find('\n')),
            "t,ee_x,ee_y,ee_z,ee_qw,ee_qx,ee_qy,ee_qz");
  // the written config alone gives the same trial, file for file
  r = Trial({(dir / "a" / "config.yaml").string(), "--out", (dir / "b").string(), "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* file : {"trajectory.csv", "events.csv", "metrics.json", "config.yaml",
                           "scene.xml", "outputs.json"}) {
    EXPECT_EQ(core::ReadFile(dir / "a" / file), core::ReadFile(dir / "b" / file)) << file;
  }
}

TEST(TrialSetCli, SetErrorsNameTheSettingAndExit64) {
  const fs::path out = testing::MakeTempDir("trial_set_errors") / "out";
  struct Case {
    std::vector<std::string> set;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{"control.lqr_rr=2"}, "error: --set control.lqr_rr=2: unknown key 'control.lqr_rr'"},
      {{"time_limit_s=1", "linger_s=-1"}, "error: --set linger_s=-1: linger_s: -1 must be >= 0"},
      {{"assistance.mode=fly"}, "error: --set assistance.mode=fly: "},
      {{"seed.x=1"},
       "error: --set seed.x=1: 'seed' is a value, not a section, so 'seed.x' cannot be set"},
      {{"time_limit_s=[1"}, "error: --set time_limit_s=[1: the value is not valid YAML"},
      {{"time_limit_s"}, "error: 'time_limit_s' is not key=value"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> args = {Base().string(), "--out", out.string(), "--quiet"};
    for (const std::string& s : c.set) {
      args.push_back("--set");
      args.push_back(s);
    }
    const testing::ShellResult r = Trial(args);
    EXPECT_EQ(r.code, 64) << c.set.back() << "\n" << r.err;
    EXPECT_TRUE(Contains(r.err, c.message)) << r.err;
    EXPECT_FALSE(fs::exists(out));
  }
  // an error of the file itself keeps its line:column
  const fs::path bad = out.parent_path() / "bad.yaml";
  core::WriteFileAtomically(bad, core::ReadFile(Base()) + "linger_s: -2\n");
  const testing::ShellResult r = Trial({bad.string(), "--set", "time_limit_s=1", "--quiet"});
  EXPECT_EQ(r.code, 65) << r.err;
  EXPECT_TRUE(Contains(r.err, "bad.yaml:15:11: linger_s: -2 must be >= 0")) << r.err;
}

TEST(TrialSetCli, OutHoldsAFolderOnlyForAResultAndRerunsReplaceIt) {
  const fs::path dir = testing::MakeTempDir("trial_out");
  const fs::path out = dir / "out";
  // a trial refused after its scene was written (the start pose): nothing at --out
  testing::ShellResult r =
      Trial({Base().string(), "--set", "control.remote_q0=[0.4, -0.6, 0.1, 1.4, 0.7, 1.2, 3.5]",
             "--out", out.string(), "--quiet"});
  EXPECT_EQ(r.code, 65) << r.err;
  EXPECT_TRUE(Contains(r.err, "joint 7 = 3.5 rad is outside its limits")) << r.err;
  EXPECT_EQ(Entries(dir), std::vector<std::string>{}) << "a failed trial left files";
  // a result; a rerun into the same folder replaces it
  r = Trial({Base().string(), "--set", "time_limit_s=0.3", "--out", out.string(), "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(Contains(r.out, "outputs in " + out.string())) << r.out;
  r = Trial({Base().string(), "--set", "time_limit_s=0.2", "--out", out.string(), "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(Contains(core::ReadFile(out / "config.yaml"), "time_limit_s: 0.2\n"));
  EXPECT_EQ(Entries(dir), std::vector<std::string>{"out"});
  // a folder holding anything else is not a trial's: refused before the trial runs
  fs::create_directories(dir / "mine");
  core::WriteFileAtomically(dir / "mine" / "notes.txt", "keep me\n");
  r = Trial({Base().string(), "--out", (dir / "mine").string(), "--quiet"});
  EXPECT_EQ(r.code, 64) << r.err;
  EXPECT_TRUE(Contains(r.err, "holds 'notes.txt', which is not a trial's output")) << r.err;
  EXPECT_EQ(core::ReadFile(dir / "mine" / "notes.txt"), "keep me\n");
}

}  // namespace
}  // namespace teleassist
