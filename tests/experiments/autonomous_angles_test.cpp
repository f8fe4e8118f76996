// Autonomous control opens the valve from initial angles it was not trained on: the paper's two
// test angles (67.5° between trained angles, 22.5° outside them) and 60° (the angle at which the
// held hand, tracking the turn states' own Gaussians, stalled the valve 14.5° short of open), with
// one grasp and no fallback, within the time direct control needs plus a margin.
#include <gtest/gtest.h>

#include <numbers>
#include <string>

#include "teleassist/core/config.hpp"
#include "teleassist/experiments/trial.hpp"
#include "testing.hpp"

namespace teleassist::experiments {
namespace {

namespace fs = std::filesystem;

constexpr double kDeg = std::numbers::pi / 180.0;
// Direct control opens the valve from these angles in 13–18 s under the example config's 0.5 s
// delay; autonomous control, which does not wait for the delayed video, gets 25 s (before the
// fix: 60° never, 67.5° at 51 s after six grasps, 22.5° no grasp at all).
constexpr double kOpenWithin = 25.0;
// The trials run past the bound, so that a slower opening is seen as one (a trial cut at the
// bound would report no success, completion −1, and the bound could not fail on its own).
constexpr double kTimeLimit = kOpenWithin + 15.0;

TrialOptions AtAngle(double degrees) {
  TrialOptions o =
      LoadTrialConfig(testing::SourceDir() / "configs" / "valve_ac.yaml", testing::SourceDir());
  o.quiet = true;
  o.valve_angle_rad = degrees * kDeg;
  o.compose.workcell.valve_angle = o.valve_angle_rad;
  o.time_limit_s = kTimeLimit;
  o.name = "ac_at_" + std::to_string(static_cast<int>(degrees * 10.0));
  return o;
}

class AutonomousAngle : public ::testing::TestWithParam<double> {};

TEST_P(AutonomousAngle, OpensTheValveWithOneGrasp) {
  const double degrees = GetParam();
  const TrialOptions o = AtAngle(degrees);
  const TrialResult r =
      RunTrial(o, fs::temp_directory_path() / ("teleassist_autonomous_angles_" + o.name));
  EXPECT_TRUE(r.success) << degrees << "°: valve at " << r.final_valve_angle_rad / kDeg
                         << "°, end error " << r.end_error_m << " m, " << r.grasps << " grasps";
  EXPECT_GE(r.completion_time_s, 0.0) << degrees << "°: never opened";
  EXPECT_LE(r.completion_time_s, kOpenWithin) << degrees << "°";
  EXPECT_EQ(r.grasps, 1) << degrees << "°";
  EXPECT_EQ(r.fallback_ticks, 0) << degrees << "°";
  EXPECT_EQ(r.mujoco_warnings, 0) << degrees << "°";
}

INSTANTIATE_TEST_SUITE_P(UntrainedAngles, AutonomousAngle, ::testing::Values(67.5, 22.5, 60.0),
                         [](const auto& param_info) {
                           return "deg" + std::to_string(static_cast<int>(param_info.param * 10));
                         });

}  // namespace
}  // namespace teleassist::experiments
