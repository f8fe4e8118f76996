#include <gtest/gtest.h>

#include <functional>
#include <numbers>

#include "teleassist/core/atomic_file.hpp"
#include "teleassist/core/config.hpp"
#include "teleassist/core/error.hpp"
#include "teleassist/experiments/trial.hpp"
#include "testing.hpp"

namespace teleassist::experiments {
namespace {

TrialOptions Parse(const std::string& text) {
  return ParseTrialConfig(core::ConfigNode::Parse(text, "trial.yaml"), testing::SourceDir());
}

std::string ErrorOf(const std::string& text) {
  try {
    Parse(text);
  } catch (const core::ConfigError& e) {
    EXPECT_EQ(e.code(), core::ExitCode::kDataError);
    return e.what();
  }
  ADD_FAILURE() << "expected a ConfigError for:\n" << text;
  return "";
}

TEST(TrialConfigTest, ResolvedConfigParsesBackToTheSameOptions) {
  const std::string defaults = ResolvedConfigYaml(TrialOptions::Defaults(testing::SourceDir()));
  EXPECT_EQ(ResolvedConfigYaml(Parse(defaults)), defaults);
  // a config that sets something in every section
  const std::string custom =
      "name: busy\nseed: 42\n"
      "task: {kind: target, target: {position: [0.7, -0.6, -0.1]}, success: {position_tolerance_m: "
      "0.02}}\n"
      "operator:\n  kind: scripted\n  scripted:\n    perception: {target_position: [0.05, 0, 0]}\n"
      "    imprecision: {tremor_rms_m: 0.001}\n    schedule: [{time_s: 2, mode: dc}]\n"
      "clutch: {mirror: false}\nuplink: {delay_s: 0.5, jitter_s: 0.05, loss: 0.1}\n"
      "downlink: {delay_s: 0.25, in_order: false}\n"
      "control: {rate_hz: 500, tracking_std_m: 0.02, master_drive: {joint_damping: 1},\n"
      "  remote_tracker: {sigma_min: 0.01, limit_margin_rad: 0.2}}\n"
      "time_limit_s: 12\nlinger_s: 0\nlog_period_s: 0.05\n"
      "video: {enabled: true, width: 320, height: 240, fps: 10}\n";
  const TrialOptions o = Parse(custom);
  EXPECT_EQ(o.name, "busy");
  EXPECT_EQ(o.seed, 42u);
  EXPECT_EQ(o.task, teleop::TaskKind::kTarget);
  EXPECT_EQ(o.scripted.task, teleop::TaskKind::kTarget);
  EXPECT_DOUBLE_EQ(o.scripted.perception.target_position.x(), 0.05);
  EXPECT_DOUBLE_EQ(o.uplink.delay_s, 0.5);
  EXPECT_FALSE(o.downlink.in_order);
  EXPECT_DOUBLE_EQ(o.control_rate_hz, 500);
  EXPECT_DOUBLE_EQ(o.remote_tracker.sigma_min, 0.01);
  EXPECT_DOUBLE_EQ(o.remote_tracker.limit_margin, 0.2);
  ASSERT_TRUE(o.video.has_value());
  EXPECT_EQ(o.video->render.width, 320);
  const std::string resolved = ResolvedConfigYaml(o);
  EXPECT_EQ(ResolvedConfigYaml(Parse(resolved)), resolved);
}

TEST(TrialConfigTest, PrintedDefaultsAreTheDefaults) {
  const std::string printed = DefaultConfigYaml(testing::SourceDir());
  EXPECT_NE(printed.find("# "), std::string::npos);  // commented
  EXPECT_EQ(ResolvedConfigYaml(Parse(printed)),
            ResolvedConfigYaml(TrialOptions::Defaults(testing::SourceDir())));
}

TEST(TrialConfigTest, AnglesAreReadInDegrees) {
  const TrialOptions o = Parse("task: {valve_angle_deg: 45, open_angle_deg: 10}\n");
  EXPECT_NEAR(o.valve_angle_rad, std::numbers::pi / 4, 1e-15);
  EXPECT_NEAR(*o.compose.workcell.valve_angle, std::numbers::pi / 4, 1e-15);
  EXPECT_NEAR(o.success.open_angle_rad, 10 * std::numbers::pi / 180, 1e-15);
  EXPECT_NEAR(o.scripted.open_angle_rad, o.success.open_angle_rad, 0.0);
}

TEST(TrialConfigTest, EveryBadKeyAndValueNamesItsPlace) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"dealy_s: 1\n", "trial.yaml:1:1: unknown key 'dealy_s'"},
      {"task: {kind: screw}\n", "trial.yaml:1:14: task.kind: unknown task 'screw'"},
      {"task:\n  grasp_tolerance_m: -1\n",
       "trial.yaml:2:22: task.grasp_tolerance_m: -1 must be > 0"},
      {"operator: {kind: person}\n", "trial.yaml:1:18: operator.kind: unknown operator 'person'"},
      {"operator: {kind: recorded}\n",
       "operator.kind is recorded but operator.recorded.file is not given"},
      {"operator:\n  scripted: {sped_m_s: 1}\n",
       "trial.yaml:2:14: unknown key 'operator.scripted.sped_m_s'"},
      {"uplink: {delay_s: -0.1}\n", "trial.yaml:1:19: uplink.delay_s"},
      {"downlink: {loss: 1.5}\n", "downlink.loss"},
      {"assistance: {mode: manual}\n", "trial.yaml:1:20: assistance.mode: unknown mode 'manual'"},
      {"assistance: {mod: sc}\n", "trial.yaml:1:14: unknown key 'assistance.mod'"},
      {"assistance: {sc: {feedforward: true}}\n",
       "trial.yaml:1:19: unknown key 'assistance.sc.feedforward'"},
      {"assistance: {ac: {horizon_steps: 0}}\n",
       "trial.yaml:1:34: assistance.ac.horizon_steps: must be in [1, 512]"},
      {"assistance: {models: [{task: screw, model: m.json}]}\n",
       "assistance.models[0].task: unknown task 'screw'"},
      {"assistance: {schedule: [{time_s: 2, mode: fast}]}\n",
       "assistance.schedule[0].mode: unknown mode 'fast'"},
      {"assistance: {blend_s: -1}\n", "assistance.blend_s: must be >= 0"},
      {"assistance: {recognize_task: true}\n",
       "assistance.recognize_task: task recognition needs models of at least two tasks"},
      {"control: {rate_hz: 0}\n", "trial.yaml:1:20: control.rate_hz: 0 must be > 0"},
      {"control: {remote_q0: [1, 2]}\n",
       "trial.yaml:1:22: control.remote_q0: expected 7 numbers, got 2"},
      {"control: {remote_tracker: {damping: -1}}\n",
       "trial.yaml:1:37: control.remote_tracker.damping: -1 must be >= 0"},
      {"control: {remote_tracker: {sigma: 1}}\n", "unknown key 'control.remote_tracker.sigma'"},
      {"video: {width: 321}\n", "video: width and height must be even"},
      {"clutch: {tool: [0, 0, 0, 0]}\n", "trial.yaml:1:16: clutch.tool: quaternion has zero norm"},
      {"seed: -3\n", "trial.yaml:1:7: seed: seed must be >= 0"},
      {"time_limit_s: abc\n", "trial.yaml:1:15: time_limit_s"},
  };
  for (const auto& [text, expected] : cases) {
    const std::string message = ErrorOf(text);
    EXPECT_NE(message.find(expected), std::string::npos)
        << "config:\n"
        << text << "message: " << message << "\nexpected to contain: " << expected;
  }
}

TEST(TrialConfigTest, RelativePathsAreRelativeToTheConfigsFolder) {
  const std::filesystem::path dir = testing::MakeTempDir("trial_paths");
  std::filesystem::create_directories(dir / "configs");
  core::WriteFileAtomically(dir / "configs" / "t.yaml",
                            "operator: {kind: recorded, recorded: {file: ../rec/demo.csv}}\n"
                            "scene: {stage: stage.xml}\nreference: ../rec/demo.csv\n");
  const TrialOptions o = LoadTrialConfig(dir / "configs" / "t.yaml", testing::SourceDir());
  EXPECT_EQ(o.recorded.file, (dir / "rec" / "demo.csv").lexically_normal());
  EXPECT_EQ(o.reference_path, (dir / "rec" / "demo.csv").lexically_normal());
  EXPECT_EQ(o.compose.stage, (dir / "configs" / "stage.xml").lexically_normal());
}

TEST(TrialConfigTest, MissingConfigFileIsMissingInput) {
  EXPECT_THROW(LoadTrialConfig("/nonexistent/trial.yaml", testing::SourceDir()),
               core::MissingInputError);
}

}  // namespace
}  // namespace teleassist::experiments
