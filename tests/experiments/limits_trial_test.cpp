// Assistance beyond the demonstrations in full trials (issue 19): shared and autonomous control on
// configurations no demonstration used (a target 7 cm outside the training poses' hull, a valve
// angle outside the trained ones); the end error taken at success; and the honest limits: a target
// out of the arm's reach is an event and direct control, and an arm held short of the model's
// reference stalls into direct control and still completes the task.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "teleassist/experiments/trial.hpp"
#include "testing.hpp"

namespace teleassist::experiments {
namespace {

namespace fs = std::filesystem;

fs::path OutDir(const std::string& name) {
  return fs::temp_directory_path() / ("teleassist_limits_trial_" + name);
}

TrialResult RunConfig(const std::string& config, const std::vector<ConfigSetting>& settings,
                      const std::string& name) {
  TrialOptions o =
      LoadTrialConfig(testing::SourceDir() / "configs" / config, testing::SourceDir(), settings);
  o.quiet = true;
  return RunTrial(o, OutDir(name));
}

// the value of the first `event` in a trial's events.csv (t,event,value,detail), NaN when none
double EventValue(const std::string& name, const std::string& event) {
  std::ifstream in(OutDir(name) / "events.csv");
  std::string line;
  while (std::getline(in, line)) {
    const std::size_t at = line.find("," + event + ",");
    if (at != std::string::npos) return std::stod(line.substr(at + event.size() + 2));
  }
  return std::numeric_limits<double>::quiet_NaN();
}

// the training poses span x 0.65..0.80, y -0.75..-0.55 (configs/demos_target.yaml): 7 cm beyond
// their hull in y
const std::vector<ConfigSetting> kTargetOutside = {{"task.target.position", "[0.72, -0.48, -0.1]"},
                                                   {"time_limit_s", "30"}};

TEST(BeyondTheDemonstrations, TargetOutsideTheTrainingHullInSharedAndAutonomousControl) {
  for (const std::string mode : {"sc", "ac"}) {
    const TrialResult r = RunConfig("target_" + mode + ".yaml", kTargetOutside, "target_" + mode);
    EXPECT_TRUE(r.success) << mode;
    // at success the tip is within the task's 1 cm (the metric is taken there)
    EXPECT_LE(r.end_error_m, 0.01) << mode;
    EXPECT_GE(r.final_error_m, 0.0) << mode;
    // the model did it: no limit sent the trial to direct control
    EXPECT_EQ(r.fallback_ticks, 0) << mode;
  }
}

// 30°: between the test angle 22.5° and the lowest training angle 45° (configs/demos_valve.yaml),
// under the paper's 1 s one-way delay
TEST(BeyondTheDemonstrations, ValveAtAnUntrainedAngleInSharedAndAutonomousControl) {
  const std::vector<ConfigSetting> settings = {{"task.valve_angle_deg", "30"},
                                               {"uplink.delay_s", "1"},
                                               {"downlink.delay_s", "1"},
                                               {"time_limit_s", "60"}};
  for (const std::string mode : {"sc", "ac"}) {
    const TrialResult r = RunConfig("valve_" + mode + ".yaml", settings, "valve_" + mode);
    EXPECT_TRUE(r.success) << mode;
    EXPECT_EQ(r.grasps, 1) << mode;
    EXPECT_EQ(r.fallback_ticks, 0) << mode;
  }
}

TEST(HonestLimits, ATargetOutOfReachIsAnEventAndDirectControlFromTheStart) {
  const TrialResult r = RunConfig(
      "target_sc.yaml", {{"task.target.position", "[1.7, -0.65, -0.1]"}, {"time_limit_s", "0.2"}},
      "out_of_reach");
  // the target lies about 1.9 m from the right shoulder: the model's insertion state stays ~46 cm
  // out of reach (position-only inverse kinematics)
  const double excess = EventValue("out_of_reach", "beyond_reach");
  EXPECT_GT(excess, 0.3);
  EXPECT_LT(excess, 0.6);
  EXPECT_EQ(r.fallback_ticks, r.steps + 1);  // every control tick (t = 0 and after each step)
}

TEST(HonestLimits, AnArmHeldShortOfTheTargetStallsIntoDirectControlAndCompletes) {
  // near the edge of the reach the tracker's singularity damping holds the tip 2.5 cm short of the
  // model's insertion pose (docs/RESULTS.md); the operator then completes it in direct control
  const TrialResult r =
      RunConfig("target_sc.yaml",
                {{"task.target.position", "[0.72, -0.82, -0.1]"}, {"time_limit_s", "30"}}, "stall");
  const double gap = EventValue("stall", "assist_stalled");
  EXPECT_GT(gap, 0.02);
  EXPECT_LT(gap, 0.04);
  EXPECT_TRUE(r.success);
  EXPECT_GT(r.fallback_ticks, 0);
  EXPECT_TRUE(std::isnan(EventValue("stall", "beyond_reach")));  // reachable, in position
}

}  // namespace
}  // namespace teleassist::experiments
