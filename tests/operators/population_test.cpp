// The operator population (population.hpp): members drawn within their ranges, reproducible alone
// and independent of the population's size, the family's behaviour over the scripted options, the
// config section's errors, and a member's command stream byte-identical across runs.

#include "teleassist/operators/population.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <set>

#include "remote_loop.hpp"
#include "teleassist/core/config.hpp"
#include "teleassist/core/error.hpp"

namespace teleassist::operators {
namespace {

PopulationOptions Population(std::uint64_t seed, int size = 20) {
  PopulationOptions p;
  p.enabled = true;
  p.seed = seed;
  p.size = size;
  return p;
}

bool Same(const Member& a, const Member& b) {
  return a.fitts_a_s == b.fitts_a_s && a.fitts_b_s_per_bit == b.fitts_b_s_per_bit &&
         a.reaction_s == b.reaction_s && a.tremor_rms_m == b.tremor_rms_m &&
         a.tremor_frequency_hz == b.tremor_frequency_hz &&
         a.unfollowed_strokes == b.unfollowed_strokes;
}

TEST(PopulationTest, MembersLieInTheirRangesAndSpreadOverThem) {
  const PopulationOptions p = Population(7, 2000);
  std::set<int> strokes;
  double a_min = 1e9, a_max = -1e9, a_sum = 0.0;
  for (int i = 0; i < p.size; ++i) {
    const Member m = DrawMember(p, i);
    EXPECT_GE(m.fitts_a_s, p.fitts_a_s.lo);
    EXPECT_LT(m.fitts_a_s, p.fitts_a_s.hi);
    EXPECT_GE(m.fitts_b_s_per_bit, p.fitts_b_s_per_bit.lo);
    EXPECT_LT(m.fitts_b_s_per_bit, p.fitts_b_s_per_bit.hi);
    EXPECT_GE(m.reaction_s, p.reaction_s.lo);
    EXPECT_LT(m.reaction_s, p.reaction_s.hi);
    EXPECT_GE(m.tremor_rms_m, p.tremor_rms_m.lo);
    EXPECT_LT(m.tremor_rms_m, p.tremor_rms_m.hi);
    EXPECT_GE(m.tremor_frequency_hz, p.tremor_frequency_hz.lo);
    EXPECT_LT(m.tremor_frequency_hz, p.tremor_frequency_hz.hi);
    strokes.insert(m.unfollowed_strokes);
    a_min = std::min(a_min, m.fitts_a_s);
    a_max = std::max(a_max, m.fitts_a_s);
    a_sum += m.fitts_a_s;
  }
  EXPECT_EQ(strokes, (std::set<int>{1, 2, 3}));  // every integer of [1, 3], nothing else
  // uniform: the mean of 2000 draws within 4 standard errors (range / √12 / √2000) of the middle
  const double width = p.fitts_a_s.hi - p.fitts_a_s.lo;
  EXPECT_NEAR(a_sum / p.size, 0.5 * (p.fitts_a_s.lo + p.fitts_a_s.hi),
              4.0 * width / std::sqrt(12.0 * p.size));
  EXPECT_LT(a_min - p.fitts_a_s.lo, 0.01 * width);
  EXPECT_LT(p.fitts_a_s.hi - a_max, 0.01 * width);
}

TEST(PopulationTest, AMemberDependsOnItsSeedAndIndexOnly) {
  // the same seed and member: the same person, whatever the population's size
  EXPECT_TRUE(Same(DrawMember(Population(3, 5), 4), DrawMember(Population(3, 500), 4)));
  EXPECT_TRUE(Same(DrawMember(Population(3), 11), DrawMember(Population(3), 11)));
  // other members and other seeds: other people
  EXPECT_FALSE(Same(DrawMember(Population(3), 0), DrawMember(Population(3), 1)));
  EXPECT_FALSE(Same(DrawMember(Population(3), 0), DrawMember(Population(4), 0)));
  // a golden member: the draws are specified bit for bit (SplitMix64, top 53 bits), so this holds
  // on every platform; it changes only when the distributions or the draw order change
  const Member m = DrawMember(Population(1), 0);
  std::printf("[ member   ] seed 1 member 0: a %.17g b %.17g reaction %.17g tremor %.17g %.17g n %d\n",
              m.fitts_a_s, m.fitts_b_s_per_bit, m.reaction_s, m.tremor_rms_m,
              m.tremor_frequency_hz, m.unfollowed_strokes);
  EXPECT_DOUBLE_EQ(m.fitts_a_s, 0.28685520296807221);
  EXPECT_DOUBLE_EQ(m.reaction_s, 0.22704414309491541);
  EXPECT_EQ(m.unfollowed_strokes, 2);
}

TEST(PopulationTest, FamilyAndMemberOverTheScriptedOptions) {
  ScriptedOptions base;
  base.task = teleop::TaskKind::kValve;
  base.perception.valve_angle_rad = 0.3;
  base.max_corrections = 3;
  base.imprecision.endpoint_scatter_m = 0.004;  // replaced: the widths give the scatter
  PopulationOptions p = Population(9);
  p.member = 5;
  const Member m = DrawMember(p, 5);
  const ScriptedOptions accepting = ApplyMember(p, base);
  EXPECT_EQ(accepting.timing, Timing::kFitts);
  EXPECT_EQ(accepting.acceptance, Acceptance::kView);
  EXPECT_EQ(accepting.fitts.a_s, m.fitts_a_s);
  EXPECT_EQ(accepting.fitts.b_s_per_bit, m.fitts_b_s_per_bit);
  EXPECT_EQ(accepting.reaction_s, m.reaction_s);
  EXPECT_EQ(accepting.imprecision.tremor_rms_m, m.tremor_rms_m);
  EXPECT_EQ(accepting.imprecision.tremor_frequency_hz, m.tremor_frequency_hz);
  EXPECT_EQ(accepting.imprecision.endpoint_scatter_m, 0.0);
  EXPECT_EQ(accepting.adaptation.unfollowed_strokes, m.unfollowed_strokes);
  EXPECT_TRUE(accepting.failed_state.enabled);
  // the rest stays the base's
  EXPECT_EQ(accepting.perception.valve_angle_rad, 0.3);
  EXPECT_EQ(accepting.max_corrections, 3);
  EXPECT_NO_THROW(ValidateScriptedOptions(accepting));
  p.family = Family::kInsisting;
  const ScriptedOptions insisting = ApplyMember(p, base);
  EXPECT_EQ(insisting.acceptance, Acceptance::kInsist);
  EXPECT_EQ(insisting.adaptation.unfollowed_strokes, 0);
  EXPECT_EQ(insisting.fitts.a_s, m.fitts_a_s);
  // applying twice changes nothing; disabled, nothing at all
  const ScriptedOptions twice = ApplyMember(p, insisting);
  EXPECT_EQ(twice.fitts.a_s, insisting.fitts.a_s);
  EXPECT_EQ(twice.acceptance, insisting.acceptance);
  p.enabled = false;
  EXPECT_EQ(ApplyMember(p, base).timing, Timing::kSpeed);
  EXPECT_EQ(ApplyMember(p, base).imprecision.endpoint_scatter_m, 0.004);
}

TEST(PopulationTest, AMembersStreamIsByteIdenticalAcrossRuns) {
  PopulationOptions p = Population(2);
  p.member = 13;
  ScriptedOptions base;
  base.task = teleop::TaskKind::kValve;
  base.perception.valve_angle_rad = -0.4;
  const ScriptedOptions o = ApplyMember(p, base);
  testloop::LoopOptions loop;
  loop.task = teleop::TaskKind::kValve;
  loop.delay_s = 0.5;
  loop.record_stream = true;
  const auto run = [&](std::uint64_t seed) {
    ScriptedOperator op;
    op.Reset(o, testloop::StartPose(), seed);
    return testloop::RunLoop(&op, loop);
  };
  const testloop::LoopResult a = run(4), b = run(4), c = run(5);
  ASSERT_TRUE(a.success);
  ASSERT_EQ(a.stream.size(), b.stream.size());
  bool differs = c.stream.size() != a.stream.size();
  for (std::size_t k = 0; k < a.stream.size(); ++k) {
    const OperatorOutput &x = a.stream[k].out, &y = b.stream[k].out;
    ASSERT_EQ(std::memcmp(x.X_cmd.p.data(), y.X_cmd.p.data(), 3 * sizeof(double)), 0) << k;
    ASSERT_EQ(std::memcmp(x.X_cmd.q.data(), y.X_cmd.q.data(), 4 * sizeof(double)), 0) << k;
    ASSERT_EQ(x.gripper_closed, y.gripper_closed) << k;
    if (!differs && k < c.stream.size()) differs = c.stream[k].out.X_cmd.p != x.X_cmd.p;
  }
  EXPECT_TRUE(differs);  // another trial seed: other scatter and tremor phases
}

std::string ConfigErrorOf(const std::string& text) {
  try {
    ParsePopulationOptions(core::ConfigNode::Parse(text, "trial.yaml"));
  } catch (const core::ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a ConfigError for:\n" << text;
  return "";
}

TEST(PopulationTest, ParsesTheSectionAndLocatesItsErrors) {
  const PopulationOptions p = ParsePopulationOptions(core::ConfigNode::Parse(
      "{seed: 4, size: 30, member: 29, family: insisting, reaction_s: [0.2, 0.3], "
      "unfollowed_strokes: [2, 2]}",
      "trial.yaml"));
  EXPECT_TRUE(p.enabled);
  EXPECT_EQ(p.seed, 4u);
  EXPECT_EQ(p.size, 30);
  EXPECT_EQ(p.member, 29);
  EXPECT_EQ(p.family, Family::kInsisting);
  EXPECT_EQ(p.reaction_s.lo, 0.2);
  EXPECT_EQ(p.reaction_s.hi, 0.3);
  EXPECT_EQ(DrawMember(p, 3).unfollowed_strokes, 2);
  EXPECT_FALSE(ParsePopulationOptions(core::ConfigNode::Parse("{enabled: false}", "t.yaml")).enabled);
  EXPECT_EQ(ConfigErrorOf("{size: 5, member: 5}"),
            "trial.yaml:1:19: member: must be in [0, 5), got 5");
  EXPECT_EQ(ConfigErrorOf("{size: 0}"), "trial.yaml:1:8: size: must be >= 1, got 0");
  EXPECT_EQ(ConfigErrorOf("{family: stubborn}"),
            "trial.yaml:1:10: family: unknown family 'stubborn' (expected one of: accepting, "
            "insisting)");
  EXPECT_EQ(ConfigErrorOf("{reaction_s: [0.3, 0.2]}"),
            "trial.yaml:1:14: reaction_s: must be [lo, hi] with lo <= hi, got [0.3, 0.2]");
  EXPECT_EQ(ConfigErrorOf("{fitts_b_s_per_bit: [0, 0.4]}"),
            "trial.yaml:1:21: fitts_b_s_per_bit: must lie above 0, got [0, 0.4]");
  EXPECT_EQ(ConfigErrorOf("{unfollowed_strokes: [1, 2.5]}"),
            "trial.yaml:1:22: unfollowed_strokes: must be whole numbers, got [1, 2.5]");
  EXPECT_EQ(ConfigErrorOf("{sede: 1}").substr(0, 36), "trial.yaml:1:2: unknown key 'sede' (");
}

TEST(PopulationTest, ScriptedKeysThePopulationSetsAreRefused) {
  const auto error = [](const std::string& text) {
    try {
      CheckScriptedWithPopulation(core::ConfigNode::Parse(text, "trial.yaml"));
    } catch (const core::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(error("{settle_s: 0.4, fitts: {grasp_width_m: 0.03}, failed_state: {retries: 1}}"), "");
  EXPECT_EQ(error("{reaction_s: 0.3}").substr(0, 54),
            "trial.yaml:1:14: reaction_s: is set by operator.popula");
  EXPECT_EQ(error("{fitts: {a_s: 0.3}}").substr(0, 30), "trial.yaml:1:15: fitts.a_s: is");
  EXPECT_EQ(error("{imprecision: {tremor_rms_m: 0}}").substr(0, 32),
            "trial.yaml:1:15: imprecision: is");
}

TEST(PopulationTest, ValidateRefusesBadOptions) {
  PopulationOptions p = Population(1, 3);
  p.member = 3;
  EXPECT_THROW(ValidatePopulationOptions(p), std::invalid_argument);
  p.member = 2;
  EXPECT_NO_THROW(ValidatePopulationOptions(p));
  p.tremor_frequency_hz = {12, 8};
  EXPECT_THROW(ValidatePopulationOptions(p), std::invalid_argument);
}

}  // namespace
}  // namespace teleassist::operators
