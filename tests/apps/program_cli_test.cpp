// The program's own command line and error printing, run as a user would (the built program): an
// unknown command is a usage error (64) also with --help, and no error message echoes a huge value
// whole.
#include <gtest/gtest.h>

#include <filesystem>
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

TEST(ProgramCli, AnUnknownCommandIsAUsageErrorAlsoWithHelp) {
  for (const std::vector<std::string>& args : {std::vector<std::string>{"frobnicate"},
                                               {"frobnicate", "--help"},
                                               {"--log-level", "warn", "frobnicate", "x.yaml"},
                                               {"--log-level=warn", "frobnicate"}}) {
    const ShellResult r = RunCli(args);
    EXPECT_EQ(r.code, 64) << args.front() << "\n" << r.out << r.err;
    EXPECT_TRUE(Contains(r.err, "error: unknown command 'frobnicate' (commands: demos, hold, "))
        << r.err;
    EXPECT_EQ(r.out, "") << "printed the help instead of refusing";
  }
  // a group's unknown subcommand names the group
  const ShellResult r = RunCli({"model", "frobnicate", "--help"});
  EXPECT_EQ(r.code, 64) << r.out << r.err;
  EXPECT_TRUE(Contains(r.err, "unknown command 'frobnicate' of 'model' (commands: inspect, "))
      << r.err;
  // what is known still works: help, a command's help, a command's positional argument
  EXPECT_EQ(RunCli({"--help"}).code, 0);
  EXPECT_EQ(RunCli({"trial", "--help"}).code, 0);
  EXPECT_EQ(RunCli({"model", "inspect", "--help"}).code, 0);
  const ShellResult missing = RunCli({"trial", "frobnicate.yaml"});
  EXPECT_EQ(missing.code, 66) << missing.err;  // a config file that does not exist
  EXPECT_FALSE(Contains(missing.err, "unknown command")) << missing.err;
}

TEST(ProgramCli, HoldAndRenderRefuseDurationsAndRatesTheLoopCannotHonour) {
  const fs::path dir = testing::MakeTempDir("program_rates");
  const std::string out = (dir / "out").string();
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"hold", "--seconds", "1e308", "--out", out},
        {"hold", "--seconds", "-1", "--out", out},
        {"hold", "--video", "--fps", "5000", "--seconds", "0.01", "--out", out},
        {"hold", "--video", "--width", "100000", "--seconds", "0.01", "--out", out},
        {"render", (testing::SourceDir() / "scenes/workcell.xml").string(), "--video",
         (dir / "v.mp4").string(), "--seconds", "1e308"}}) {
    const ShellResult r = RunCli(args);
    EXPECT_EQ(r.code, 64) << args[1] << " " << args[2] << ": " << r.err;
    EXPECT_TRUE(Contains(r.err, "out of range") || Contains(r.err, "even and 2..8192") ||
                Contains(r.err, "0 < S <= 3600"))
        << r.err;
  }
  EXPECT_FALSE(fs::exists(out));
  EXPECT_TRUE(Contains(RunCli({"hold", "--video", "--fps", "5000", "--out", out}).err,
                       "--fps 5000 out of range 1..1000 (frames are rendered on physics steps"));
}

TEST(ProgramCli, AHugeValueIsNotEchoedWhole) {
  const fs::path dir = testing::MakeTempDir("program_echo");
  const std::string huge(1 << 20, 'x');
  // a value the config reader echoes (capped at 200 bytes) and one another module's message
  // echoes (an unknown mode: capped by the program's last line of defence)
  for (const std::string& text :
       {"seed: " + huge + "\n", "assistance: {mode: " + huge + "}\n", "? " + huge + "\n: 1\n"}) {
    core::WriteFileAtomically(dir / "t.yaml", text);
    const ShellResult r =
        RunCli({"trial", (dir / "t.yaml").string(), "--out", (dir / "out").string()});
    EXPECT_EQ(r.code, 65) << r.err.substr(0, 300);
    EXPECT_LT(r.err.size(), 1500u) << r.err.substr(0, 300);
    EXPECT_TRUE(Contains(r.err, "(1048576 bytes)") || Contains(r.err, "bytes left out"))
        << r.err.substr(0, 1500);
    EXPECT_TRUE(Contains(r.err, "t.yaml:1:")) << r.err.substr(0, 300);
  }
}

}  // namespace
}  // namespace teleassist
