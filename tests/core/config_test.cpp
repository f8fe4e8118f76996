#include "teleassist/core/config.hpp"

#include <gtest/gtest.h>

#include "teleassist/core/error.hpp"
#include "testing.hpp"

namespace teleassist::core {
namespace {

constexpr const char* kText =
    "duration_s: 2.5\n"
    "seed: 7\n"
    "video: true\n"
    "name: hold\n"
    "workcell:\n"
    "  valve_angle: 0.3\n"
    "  target: [0.7, -0.3, 0.9]\n";

std::string MessageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.code(), ExitCode::kDataError);
    return e.what();
  }
  ADD_FAILURE() << "expected a ConfigError";
  return "";
}

TEST(ConfigTest, ReadsTypedValuesAndDefaults) {
  const ConfigNode root = ConfigNode::Parse(kText, "trial.yaml");
  EXPECT_DOUBLE_EQ(root.GetDouble("duration_s"), 2.5);
  EXPECT_EQ(root.GetInt("seed"), 7);
  EXPECT_TRUE(root.GetBool("video"));
  EXPECT_EQ(root.GetString("name"), "hold");
  EXPECT_DOUBLE_EQ(root.GetDouble("missing", 4.0), 4.0);
  const ConfigNode workcell = root.Child("workcell");
  EXPECT_EQ(workcell.path(), "workcell");
  EXPECT_TRUE(testing::CompareMatrices(workcell.GetVector("target", 3),
                                       Eigen::Vector3d(0.7, -0.3, 0.9), 0.0));
  EXPECT_EQ(root.Keys().size(), 5u);
}

TEST(ConfigTest, UnknownKeyNamesLineColumnAndAlternatives) {
  const ConfigNode root = ConfigNode::Parse("delay_s: 1\ndealy_s: 2\n", "sweep.yaml");
  EXPECT_EQ(MessageOf([&] {
              root.ExpectKeys({"delay_s", "jitter_s"});
            }),
            "sweep.yaml:2:1: unknown key 'dealy_s' (expected one of: delay_s, jitter_s)");
  const ConfigNode nested = ConfigNode::Parse(kText, "trial.yaml").Child("workcell");
  EXPECT_EQ(MessageOf([&] { nested.ExpectKeys({"valve_angle"}); }),
            "trial.yaml:7:3: unknown key 'workcell.target' (expected one of: valve_angle)");
}

TEST(ConfigTest, WrongTypesAndSizes) {
  const ConfigNode root = ConfigNode::Parse(kText, "trial.yaml");
  EXPECT_EQ(MessageOf([&] { root.GetDouble("name"); }),
            "trial.yaml:4:7: name: expected a finite number, got 'hold'");
  EXPECT_EQ(MessageOf([&] { root.Child("workcell").GetVector("target", 7); }),
            "trial.yaml:7:11: workcell.target: expected 7 numbers, got 3");
  EXPECT_EQ(MessageOf([&] { root.GetInt("duration_s"); }),
            "trial.yaml:1:13: duration_s: expected an integer, got '2.5'");
  EXPECT_EQ(MessageOf([&] { root.Child("nope"); }), "trial.yaml:1:1: missing key 'nope'");
  EXPECT_EQ(MessageOf([&] { root.GetBool("seed"); }),
            "trial.yaml:2:7: seed: expected true or false, got '7'");
}

TEST(ConfigTest, SyntaxErrorHasPlace) {
  const std::string message = MessageOf([] { ConfigNode::Parse("a: [1, 2\nb: 3\n", "bad.yaml"); });
  EXPECT_EQ(message.rfind("bad.yaml:", 0), 0u) << message;
  EXPECT_NE(message.find("not valid YAML"), std::string::npos) << message;
}

TEST(ConfigTest, MissingFile) {
  EXPECT_THROW(ConfigNode::LoadFile("/nonexistent/trial.yaml"), MissingInputError);
}

}  // namespace
}  // namespace teleassist::core
