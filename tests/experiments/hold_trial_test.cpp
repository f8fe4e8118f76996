#include "teleassist/experiments/hold_trial.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "teleassist/core/atomic_file.hpp"
#include "teleassist/core/csv.hpp"
#include "teleassist/core/error.hpp"
#include "testing.hpp"

namespace teleassist::experiments {
namespace {

// gravity compensation with exact bias forces holds a pose up to integration drift; 1 mm is the
// foundation issue's bound over 2 s
constexpr double kHoldToleranceM = 1e-3;

HoldTrialOptions ShortTrial(const std::string& label) {
  HoldTrialOptions options = HoldTrialOptions::Defaults(testing::SourceDir());
  options.duration_s = 0.5;
  options.out_dir = testing::MakeTempDir(label);
  options.quiet = true;
  return options;
}

TEST(HoldTrialTest, HoldsPoseAndWritesOutputs) {
  HoldTrialOptions options = ShortTrial("hold");
  options.duration_s = 2.0;
  const HoldTrialResult r = RunHoldTrial(options);
  EXPECT_LT(r.master_drift_m, kHoldToleranceM);
  EXPECT_LT(r.remote_drift_m, kHoldToleranceM);
  EXPECT_LE(r.max_torque_fraction, 1.0);
  EXPECT_EQ(r.saturated_steps, 0);
  EXPECT_EQ(r.mujoco_warnings, 0);
  EXPECT_NEAR(r.sim_time_s, 2.0, 1e-9);

  const core::CsvTable state = core::ReadCsv(options.out_dir / "state.csv");
  EXPECT_EQ(state.columns.size(), 1u + 14u + 6u);
  EXPECT_EQ(state.values.rows(), 201);  // every 10 ms over 2 s, both ends included
  // MuJoCo accumulates time by += dt: 2000 additions of 1e-3 carry ~1e-13 of round-off
  EXPECT_NEAR(state.Column("t")(200), 2.0, 1e-9);
  const nlohmann::json metrics =
      nlohmann::json::parse(core::ReadFile(options.out_dir / "metrics.json"));
  EXPECT_EQ(metrics["steps"].get<long>(), r.steps);
  EXPECT_TRUE(std::filesystem::exists(options.out_dir / "scene.xml"));
}

TEST(HoldTrialTest, SameInputsGiveByteIdenticalLogs) {
  HoldTrialOptions a = ShortTrial("det_a");
  HoldTrialOptions b = ShortTrial("det_b");
  RunHoldTrial(a);
  RunHoldTrial(b);
  for (const char* file : {"state.csv", "metrics.json", "scene.xml"}) {
    EXPECT_EQ(core::ReadFile(a.out_dir / file), core::ReadFile(b.out_dir / file)) << file;
  }
}

TEST(HoldTrialTest, StartPoseOutsideLimitsIsRefused) {
  HoldTrialOptions options = ShortTrial("limits");
  options.remote_q0(3) = 3.0;  // e1 upper limit is 2.618
  try {
    RunHoldTrial(options);
    FAIL() << "expected UsageError";
  } catch (const core::UsageError& e) {
    EXPECT_NE(
        std::string(e.what()).find("remote start pose: joint 4 = 3 rad is outside its limits"),
        std::string::npos)
        << e.what();
  }
}

TEST(HoldTrialTest, VideoIsWritten) {
  HoldTrialOptions options = ShortTrial("video");
  options.duration_s = 0.3;
  TrialVideo video;
  video.render.camera = "overview";
  video.render.width = 160;
  video.render.height = 120;
  video.video.fps = 20;
  options.video = video;
  const HoldTrialResult r = RunHoldTrial(options);
  EXPECT_EQ(r.video_frames, 7);  // t = 0, 0.05, ..., 0.3
  EXPECT_GT(std::filesystem::file_size(options.out_dir / "hold.mp4"), 1000u);
  for (const std::filesystem::directory_entry& e :
       std::filesystem::directory_iterator(options.out_dir)) {
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  }
}

}  // namespace
}  // namespace teleassist::experiments
