// Operators of a population in full teleoperation trials (issue 20): the config section round
// trips and refuses what it sets, a trial ends when its operator gives up instead of idling to the
// time limit, and a population's member gives byte-identical outputs.
#include <gtest/gtest.h>

#include "teleassist/core/atomic_file.hpp"
#include "teleassist/core/config.hpp"
#include "teleassist/core/error.hpp"
#include "teleassist/experiments/trial.hpp"
#include "testing.hpp"

namespace teleassist::experiments {
namespace {

namespace fs = std::filesystem;

TrialOptions Parse(const std::string& text) {
  TrialOptions o =
      ParseTrialConfig(core::ConfigNode::Parse(text, "trial.yaml"), testing::SourceDir());
  o.quiet = true;
  return o;
}

fs::path OutDir(const std::string& name) {
  return fs::temp_directory_path() / ("teleassist_operator_trial_" + name);
}

const char* kTarget =
    "task: {kind: target}\n"
    "operator:\n"
    "  scripted: {perception: {target_position: [0, 0.05, 0]}, relearn_factor: 1}\n"
    "  population: {seed: 3, size: 20, member: 4, family: insisting}\n"
    "uplink: {delay_s: 0.5}\ndownlink: {delay_s: 0.5}\ntime_limit_s: 60\n";

TEST(OperatorTrialTest, PopulationConfigRoundTripsAndAppliesTheMember) {
  const TrialOptions o = Parse(kTarget);
  EXPECT_TRUE(o.population.enabled);
  EXPECT_EQ(o.population.member, 4);
  EXPECT_EQ(o.scripted.timing, operators::Timing::kFitts);
  EXPECT_EQ(o.scripted.acceptance, operators::Acceptance::kInsist);
  EXPECT_EQ(o.scripted.reaction_s, operators::DrawMember(o.population, 4).reaction_s);
  EXPECT_EQ(o.scripted.relearn_factor, 1.0);  // the scripted section's own keys stay
  const std::string resolved = ResolvedConfigYaml(o);
  EXPECT_EQ(resolved.find("reaction_s:"), resolved.rfind("reaction_s:"));  // the range only
  EXPECT_EQ(ResolvedConfigYaml(Parse(resolved)), resolved);
  // another member in the resolved config: that member's skill
  std::string other = resolved;
  other.replace(other.find("member: 4"), 9, "member: 7");
  EXPECT_EQ(Parse(other).scripted.fitts.a_s, operators::DrawMember(o.population, 7).fitts_a_s);
}

TEST(OperatorTrialTest, ScriptedKeysThePopulationSetsAreErrors) {
  try {
    Parse("operator:\n  scripted: {reaction_s: 0.3}\n  population: {size: 4}\n");
    ADD_FAILURE() << "no error";
  } catch (const core::ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              "trial.yaml:2:26: operator.scripted.reaction_s: is set by operator.population for "
              "each member (docs/OPERATOR.md); change the population's ranges or family instead, "
              "or leave the population out");
  }
  // a disabled population leaves the scripted section alone
  EXPECT_EQ(Parse("operator:\n  scripted: {reaction_s: 0.3}\n  population: {enabled: false}\n")
                .scripted.reaction_s,
            0.3);
}

TEST(OperatorTrialTest, TrialEndsWhenTheOperatorGivesUp) {
  // an insisting operator that never revises its belief (relearn_factor 1) of a target 5 cm off:
  // its inserts land where it believes the target is, the feedback never shows success, and after
  // its retries it gives up; the trial ends linger_s later instead of idling to the 60 s limit
  TrialOptions o = Parse(kTarget);
  const TrialResult r = RunTrial(o, OutDir("gives_up"));
  EXPECT_FALSE(r.success);
  EXPECT_TRUE(r.operator_gave_up);
  EXPECT_EQ(r.operator_failed_attempts, o.scripted.failed_state.retries + 1);
  EXPECT_GT(r.operator_gave_up_time_s, 0.0);
  EXPECT_NEAR(r.sim_time_s, r.operator_gave_up_time_s + o.linger_s, 2e-3);
  EXPECT_LT(r.sim_time_s, 0.75 * o.time_limit_s);
  const std::string events = core::ReadFile(OutDir("gives_up") / "events.csv");
  EXPECT_NE(events.find(",operator_gave_up,1,"), std::string::npos) << events;
  EXPECT_NE(events.find(",operator_member,4,member 4 of 20 (seed 3 insisting)"), std::string::npos)
      << events;
  const std::string metrics = core::ReadFile(OutDir("gives_up") / "metrics.json");
  EXPECT_NE(metrics.find("\"operator_gave_up\": true"), std::string::npos) << metrics;
  // the operator that sees the view corrects by what it sees and succeeds in the same scene
  std::string accepting = kTarget;
  accepting.replace(accepting.find("insisting"), 9, "accepting");
  const TrialResult view = RunTrial(Parse(accepting), OutDir("accepting"));
  EXPECT_TRUE(view.success);
  EXPECT_FALSE(view.operator_gave_up);
}

TEST(OperatorTrialTest, APopulationMemberGivesByteIdenticalOutputs) {
  std::string text = kTarget;
  text.replace(text.find("insisting"), 9, "accepting");
  const TrialOptions o = Parse(text);
  RunTrial(o, OutDir("same_a"));
  RunTrial(o, OutDir("same_b"));
  for (const char* file : {"trajectory.csv", "events.csv", "metrics.json", "config.yaml"}) {
    EXPECT_EQ(core::ReadFile(OutDir("same_a") / file), core::ReadFile(OutDir("same_b") / file))
        << file;
  }
  // another member differs
  TrialOptions other = o;
  other.population.member = 5;
  other.scripted = operators::ApplyMember(other.population, other.scripted);
  RunTrial(other, OutDir("same_c"));
  EXPECT_NE(core::ReadFile(OutDir("same_a") / "trajectory.csv"),
            core::ReadFile(OutDir("same_c") / "trajectory.csv"));
}

}  // namespace
}  // namespace teleassist::experiments
