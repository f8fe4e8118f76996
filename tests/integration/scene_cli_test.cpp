// `teleassist scene` run as a program: exit codes, messages, and no MUJOCO_LOG.TXT.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "testing.hpp"

namespace teleassist {
namespace {

using ::testing::ContainsRegex;
using ::testing::HasSubstr;

struct ProgramRun {
  int code = -1;
  std::string out, err;
};

std::string Slurp(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Runs `teleassist <args>` in `dir` (a fresh folder), capturing stdout and stderr.
ProgramRun Teleassist(const std::filesystem::path& dir, const std::string& args) {
  const std::string command =
      "cd '" + dir.string() + "' && '" TELEASSIST_PROGRAM "' " + args + " > out.txt 2> err.txt";
  const int status = std::system(command.c_str());
  ProgramRun run;
  run.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.out = Slurp(dir / "out.txt");
  run.err = Slurp(dir / "err.txt");
  return run;
}

std::string Data(const std::string& name) {
  return (testing::SourceDir() / "tests" / "data" / "robot" / name).string();
}

TEST(SceneCli, ComposeThenCheckListsTheRobot) {
  const std::filesystem::path dir = testing::MakeTempDir("scene_cli_compose");
  const ProgramRun compose = Teleassist(dir, "scene compose --out composed.xml");
  ASSERT_EQ(compose.code, 0) << compose.err;
  ASSERT_TRUE(std::filesystem::exists(dir / "composed.xml"));
  // the composed file loads from another folder and is checked as it is (no --arm)
  std::filesystem::create_directory(dir / "elsewhere");
  const ProgramRun check = Teleassist(dir / "elsewhere", "scene check ../composed.xml");
  ASSERT_EQ(check.code, 0) << check.err;
  EXPECT_THAT(check.out, HasSubstr("nq 15, nv 15, nu 14"));
  EXPECT_THAT(check.out, HasSubstr("remote_s1"));
  EXPECT_THAT(check.out, HasSubstr("range [-2.147, 1.047]"));
  EXPECT_THAT(check.out, HasSubstr("ctrlrange [-100, 100]"));
  EXPECT_THAT(check.out, HasSubstr("grasp_weld (inactive)"));
  EXPECT_THAT(check.out, HasSubstr("contacts at qpos0: 0"));
  EXPECT_FALSE(std::filesystem::exists(dir / "MUJOCO_LOG.TXT"));
  EXPECT_FALSE(std::filesystem::exists(dir / "elsewhere" / "MUJOCO_LOG.TXT"));
}

TEST(SceneCli, ConfigSectionMovesTheValve) {
  const std::filesystem::path dir = testing::MakeTempDir("scene_cli_config");
  std::ofstream(dir / "trial.yaml") << "workcell:\n  valve: {angle: 3.0}\n";
  const ProgramRun compose = Teleassist(dir, "scene compose --config trial.yaml --out c.xml");
  ASSERT_EQ(compose.code, 0) << compose.err;
  EXPECT_THAT(Slurp(dir / "c.xml"), HasSubstr("ref=\"3\""));
  std::ofstream(dir / "typo.yaml") << "workcell:\n  valve: {angel: 3.0}\n";
  const ProgramRun typo = Teleassist(dir, "scene compose --config typo.yaml --out c.xml");
  EXPECT_EQ(typo.code, 65);
  EXPECT_THAT(typo.err, HasSubstr("error: typo.yaml:2:11: unknown key 'workcell.valve.angel'"));
}

TEST(SceneCli, ErrorsGiveTheMessageAndTheExitCode) {
  const std::filesystem::path dir = testing::MakeTempDir("scene_cli_errors");
  const ProgramRun malformed = Teleassist(dir, "scene check '" + Data("malformed_stage.xml") + "'");
  EXPECT_EQ(malformed.code, 65);
  EXPECT_THAT(malformed.err, ContainsRegex("error: .*malformed_stage.xml:[0-9]+: "));
  EXPECT_THAT(malformed.err, HasSubstr("malformed XML"));

  const ProgramRun mujoco_error =
      Teleassist(dir, "scene check '" + Data("bad_mujoco_stage.xml") + "'");
  EXPECT_EQ(mujoco_error.code, 65);
  EXPECT_THAT(mujoco_error.err,
              HasSubstr("error: " + Data("bad_mujoco_stage.xml") + " (composed with "));
  EXPECT_THAT(mujoco_error.err, HasSubstr("colour"));

  const std::string stage = (testing::SourceDir() / "scenes" / "workcell.xml").string();
  const ProgramRun broken_urdf =
      Teleassist(dir, "scene check '" + stage + "' --arm '" + Data("missing_effort.urdf") + "'");
  EXPECT_EQ(broken_urdf.code, 65);
  EXPECT_THAT(broken_urdf.err, HasSubstr("error: " + Data("missing_effort.urdf") +
                                         ":joint 'j2': no <limit> effort"));

  const ProgramRun missing = Teleassist(dir, "scene check no_such_stage.xml");
  EXPECT_EQ(missing.code, 66);
  EXPECT_THAT(missing.err, HasSubstr("error: no_such_stage.xml"));

  const ProgramRun missing_arm =
      Teleassist(dir, "scene compose --arm no_such_arm.urdf --out x.xml");
  EXPECT_EQ(missing_arm.code, 66);
  EXPECT_THAT(missing_arm.err, HasSubstr("no_such_arm.urdf"));
  EXPECT_FALSE(std::filesystem::exists(dir / "x.xml"));

  const ProgramRun usage = Teleassist(dir, "scene compose");
  EXPECT_EQ(usage.code, 64);
  EXPECT_THAT(usage.err, HasSubstr("--out"));
  EXPECT_FALSE(std::filesystem::exists(dir / "MUJOCO_LOG.TXT"));
}

TEST(SceneCli, TheGenericArmChecksToo) {
  const std::filesystem::path dir = testing::MakeTempDir("scene_cli_generic");
  const std::string stage = (testing::SourceDir() / "scenes" / "workcell.xml").string();
  const ProgramRun check =
      Teleassist(dir, "scene check '" + stage + "' --arm '" + Data("three_link_arm.urdf") + "'");
  ASSERT_EQ(check.code, 0) << check.err;
  EXPECT_THAT(check.out, HasSubstr("nu 6"));
  EXPECT_THAT(check.out, HasSubstr("remote_j3"));
  EXPECT_THAT(check.out, HasSubstr("slide range [0, 0.1]"));
}

}  // namespace
}  // namespace teleassist
