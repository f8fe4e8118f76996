#include "teleassist/sim/model.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

#include "sim_fixture.hpp"
#include "teleassist/core/atomic_file.hpp"
#include "teleassist/core/error.hpp"
#include "teleassist/sim/simulation.hpp"
#include "testing.hpp"

namespace teleassist::sim {
namespace {

using testing::MujocoTest;

constexpr char kPendulum[] = R"(<mujoco model="pendulum">
  <compiler angle="radian"/>
  <worldbody>
    <body name="bob" pos="0 0 1">
      <joint name="swing" type="hinge" axis="0 1 0"/>
      <geom type="sphere" size="0.05" pos="0 0 -0.5" mass="1"/>
      <site name="tip" pos="0 0 -0.5"/>
    </body>
  </worldbody>
</mujoco>
)";

// line 5 has a `range` without `limited`: a compile error in 2.2.2 (autolimits defaults to false)
constexpr char kRangeWithoutLimited[] = R"(<mujoco model="bad">
  <compiler angle="radian"/>
  <worldbody>
    <body name="b">
      <joint name="j" type="hinge" range="-1 1"/>
      <geom type="sphere" size="0.05"/>
    </body>
  </worldbody>
</mujoco>
)";

class ModelTest : public MujocoTest {};

TEST_F(ModelTest, LoadsFromStringAndFile) {
  const Model from_string = Model::FromString(kPendulum, "pendulum.xml");
  EXPECT_EQ(from_string.get()->nq, 1);
  EXPECT_EQ(from_string.name(), "pendulum.xml");
  EXPECT_EQ(ModelLabel(from_string.get()), "model 'pendulum'");

  const std::filesystem::path file = testing::MakeTempDir("sim_model") / "pendulum.xml";
  core::WriteFileAtomically(file, kPendulum);
  const Model from_file = Model::FromFile(file);
  EXPECT_EQ(from_file.get()->nbody, 2);
  EXPECT_EQ(from_file.name(), file.string());
}

TEST_F(ModelTest, MalformedXmlNamesTheFileAndGivesMujocosMessage) {
  const std::string truncated = std::string(kPendulum).substr(0, 120);
  try {
    Model::FromString(truncated, "scenes/broken.xml");
    FAIL() << "expected FileFormatError";
  } catch (const core::FileFormatError& e) {
    EXPECT_EQ(e.code(), core::ExitCode::kDataError);
    EXPECT_EQ(e.file(), "scenes/broken.xml");
    EXPECT_NE(e.problem().find("XML parse error"), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind("scenes/broken.xml:", 0), 0u) << e.what();
  }
  // the same from a file on disk
  const std::filesystem::path file = testing::MakeTempDir("sim_model") / "broken.xml";
  core::WriteFileAtomically(file, truncated);
  try {
    Model::FromFile(file);
    FAIL() << "expected FileFormatError";
  } catch (const core::FileFormatError& e) {
    EXPECT_EQ(e.file(), file.string());
    EXPECT_NE(e.problem().find("XML parse error"), std::string::npos) << e.what();
  }
}

TEST_F(ModelTest, CompileErrorGivesTheLine) {
  try {
    Model::FromString(kRangeWithoutLimited, "bad.xml");
    FAIL() << "expected FileFormatError";
  } catch (const core::FileFormatError& e) {
    EXPECT_EQ(e.place(), "5") << e.what();
    EXPECT_NE(e.problem().find("joint has `range` but not `limited`"), std::string::npos)
        << e.what();
    EXPECT_EQ(std::string(e.what()).rfind("bad.xml:5: Error: joint has `range`", 0), 0u)
        << e.what();
  }
}

TEST_F(ModelTest, MissingFileIsMissingInput) {
  try {
    Model::FromFile("/nonexistent_teleassist/scene.xml");
    FAIL() << "expected MissingInputError";
  } catch (const core::MissingInputError& e) {
    EXPECT_EQ(e.code(), core::ExitCode::kNoInput);
    EXPECT_STREQ(e.what(), "/nonexistent_teleassist/scene.xml: no such file");
  }
  const std::filesystem::path folder = testing::MakeTempDir("sim_model");
  EXPECT_THROW(Model::FromFile(folder), core::MissingInputError);
}

TEST_F(ModelTest, CopyIsIndependent) {
  const Model model = Model::FromString(kPendulum, "pendulum.xml");
  Model copy = model.Copy();
  copy.get_mutable()->opt.timestep = 0.01;
  EXPECT_NE(model.get()->opt.timestep, 0.01);
  EXPECT_EQ(copy.get()->nq, model.get()->nq);
  EXPECT_EQ(copy.name(), model.name());
}

// MuJoCo's default handlers write MUJOCO_LOG.TXT in the working folder; ours never do
TEST_F(ModelTest, NoMujocoLogFileIsWritten) {
  const std::filesystem::path previous = std::filesystem::current_path();
  const std::filesystem::path folder = testing::MakeTempDir("sim_nolog");
  std::filesystem::current_path(folder);
  // a load error, a warning and a fatal engine error
  EXPECT_THROW(Model::FromString("<mujoco><worldbody>", "x.xml"), core::FileFormatError);
  Model model = Model::FromString(kPendulum, "pendulum.xml");
  Data data(model);
  data.get()->qvel[0] = 1e20;
  EXPECT_THROW(Step(model.get(), data.get(), 1), DivergenceError);
  ExpectWarnings(1);
  model.get_mutable()->opt.integrator = 99;
  EXPECT_THROW(Step(model.get(), data.get(), 1), MujocoError);
  std::filesystem::current_path(previous);
  EXPECT_FALSE(std::filesystem::exists(folder / "MUJOCO_LOG.TXT"));
}

}  // namespace
}  // namespace teleassist::sim
