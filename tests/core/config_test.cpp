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

TEST(ConfigTest, DuplicateKeysAreRefusedNamingBothPlaces) {
  // yaml-cpp keeps both entries and `node[key]` returns the first: silently ignoring the second
  EXPECT_EQ(MessageOf([] { ConfigNode::Parse("seed: 1\nname: a\nseed: 2\n", "dup.yaml"); }),
            "dup.yaml:3:1: key 'seed' appears twice, at 1:1 and 3:1");
  EXPECT_EQ(MessageOf([] {
              ConfigNode::Parse("uplink:\n  delay_s: 1\n  jitter_s: 0\n  delay_s: 2\n", "t.yaml");
            }),
            "t.yaml:4:3: key 'uplink.delay_s' appears twice, at 2:3 and 4:3");
  // in a flow map inside a list
  EXPECT_EQ(MessageOf([] { ConfigNode::Parse("s: [{a: 1, a: 2}]\n", "f.yaml"); }),
            "f.yaml:1:12: key 's[0].a' appears twice, at 1:6 and 1:12");
  // the same key in two different maps is fine
  EXPECT_NO_THROW(ConfigNode::Parse("a: {x: 1}\nb: {x: 2}\n", "ok.yaml"));
}

TEST(ConfigTest, TextThatIsNotUtf8IsRefusedWithItsPlaceAndKey) {
  EXPECT_EQ(MessageOf([] {
              ConfigNode::Parse(
                  "seed: 1\nname: \"ab\xff"
                  "cd\"\n",
                  "u.yaml");
            }),
            "u.yaml:2:7: name: not valid UTF-8 (byte 0xff at offset 2 of the value)");
  // a truncated sequence, an overlong encoding and a surrogate are invalid too
  for (const char* bad : {"a\xc3", "\xc0\xaf", "\xed\xa0\x80", "\xf4\x90\x80\x80"}) {
    const std::string text = std::string("x:\n  k: [1, '") + bad + "']\n";
    const std::string m = MessageOf([&] { ConfigNode::Parse(text, "u.yaml"); });
    EXPECT_NE(m.find("u.yaml:2:10: x.k[1]: not valid UTF-8"), std::string::npos) << m;
  }
  // in a key
  EXPECT_EQ(MessageOf([] {
              ConfigNode::Parse(
                  "na\xfe"
                  "me: 1\n",
                  "k.yaml");
            }),
            "k.yaml:1:1: not valid UTF-8 (byte 0xfe at offset 2 of a key)");
  // valid multi-byte text passes
  const ConfigNode ok =
      ConfigNode::Parse("name: \"Ventil \xc3\xb6\xe2\x82\xac\xf0\x9f\x98\x80\"\n", "ok.yaml");
  EXPECT_EQ(ok.GetString("name"), "Ventil \xc3\xb6\xe2\x82\xac\xf0\x9f\x98\x80");
}

TEST(ConfigTest, DeepNestingGetsARealMessage) {
  std::string deep;
  for (int i = 0; i < 5000; ++i) deep += "[";
  std::string m = MessageOf([&] { ConfigNode::Parse("a: " + deep + "\n", "deep.yaml"); });
  EXPECT_EQ(m.rfind("deep.yaml:", 0), 0u) << m;  // at the place yaml-cpp stopped
  EXPECT_NE(m.find("nested more than 64 levels deep"), std::string::npos) << m;
  EXPECT_EQ(m.find("bad file"), std::string::npos) << m;
  // 70 levels: parsed by yaml-cpp, refused by the project limit at the first node too deep
  std::string text = "a: ";
  for (int i = 0; i < 70; ++i) text += "[";
  for (int i = 0; i < 70; ++i) text += "]";
  m = MessageOf([&] { ConfigNode::Parse(text + "\n", "deep.yaml"); });
  std::string path = "a";
  for (int i = 0; i < 64; ++i) path += "[0]";
  EXPECT_EQ(m, "deep.yaml:1:68: " + path +
                   ": nested more than 64 levels deep (a config nests at most 64)");
}

TEST(ConfigTest, AliasesCannotBlowUpTheCheck) {
  // a "billion laughs" document: small text, 10^9 values once the aliases are followed
  std::string text = "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i < 9; ++i) {
    text += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [";
    for (int k = 0; k < 10; ++k) text += (k ? ", *a" : "*a") + std::to_string(i - 1);
    text += "]\n";
  }
  const std::string m = MessageOf([&] { ConfigNode::Parse(text, "bomb.yaml"); });
  EXPECT_NE(m.find("more than 1000000 values"), std::string::npos) << m;
}

TEST(ConfigTest, LongValuesAreEchoedCappedAt200Bytes) {
  const std::string big(1 << 20, '7');
  const std::string m =
      MessageOf([&] { ConfigNode::Parse("seed: " + big + "x\n", "big.yaml").GetInt("seed"); });
  EXPECT_LT(m.size(), 400u) << m.substr(0, 400);
  EXPECT_NE(m.find("got '" + std::string(200, '7') + "\xe2\x80\xa6 (1048577 bytes)'"),
            std::string::npos)
      << m.substr(0, 400);
  EXPECT_EQ(EchoValue("short"), "short");
  EXPECT_EQ(EchoValue(std::string(200, 'a')), std::string(200, 'a'));
  // cut on a character boundary: 199 bytes of 'a', then a 2-byte character that would cross 200
  EXPECT_EQ(EchoValue(std::string(199, 'a') + "\xc3\xb6" + "b"),
            std::string(199, 'a') + "\xe2\x80\xa6 (202 bytes)");
  // control characters are shown escaped, not written raw to the terminal
  EXPECT_EQ(EchoValue("a\x1b[2Jb"), "a\\x1b[2Jb");
  // so is an unknown key
  const std::string k = MessageOf([&] {
    ConfigNode::Parse(std::string(1000, 'k') + ": 1\n", "key.yaml").ExpectKeys({"seed"});
  });
  EXPECT_NE(k.find("(1000 bytes)"), std::string::npos) << k;
  EXPECT_LT(k.size(), 400u) << k;
}

TEST(ConfigTest, SixtyFourBitIntegers) {
  const ConfigNode root = ConfigNode::Parse(
      "a: 18446744073709551615\nb: -1\nc: 18446744073709551616\nd: 1e3\n", "i.yaml");
  EXPECT_EQ(root.Child("a").AsUint64(), 18446744073709551615ull);
  EXPECT_EQ(MessageOf([&] { root.Child("b").AsUint64(); }),
            "i.yaml:2:4: b: expected an integer 0..18446744073709551615, got '-1'");
  EXPECT_EQ(MessageOf([&] { root.Child("c").AsUint64(); }),
            "i.yaml:3:4: c: expected an integer 0..18446744073709551615, got "
            "'18446744073709551616'");
  EXPECT_THROW(root.Child("d").AsUint64(), ConfigError);
}

}  // namespace
}  // namespace teleassist::core
