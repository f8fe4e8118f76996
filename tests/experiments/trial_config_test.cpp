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
      {"seed: -3\n", "trial.yaml:1:7: seed: expected an integer 0..18446744073709551615, got '-3'"},
      {"time_limit_s: abc\n", "trial.yaml:1:15: time_limit_s"},
  };
  for (const auto& [text, expected] : cases) {
    const std::string message = ErrorOf(text);
    EXPECT_NE(message.find(expected), std::string::npos)
        << "config:\n"
        << text << "message: " << message << "\nexpected to contain: " << expected;
  }
}

TEST(TrialConfigTest, RatesAndPeriodsAreBoundedByWhatTheLoopHonours) {
  // the project stage steps the physics at 1 kHz (timestep 0.001 s)
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"control: {rate_hz: 2000}\n",
       "trial.yaml:1:20: control.rate_hz: 2000 Hz is above the physics rate 1000 Hz"},
      {"control: {rate_hz: 1e308}\n", "control.rate_hz: 1e+308 Hz is above the physics rate"},
      {"control: {rate_hz: 300}\n",
       "trial.yaml:1:20: control.rate_hz: 300 Hz is not the physics rate 1000 Hz divided by a "
       "whole number"},
      {"uplink: {send_rate_hz: 2000}\n",
       "trial.yaml:1:24: uplink.send_rate_hz: 2000 Hz is above the control rate 1000 Hz"},
      {"control: {rate_hz: 100}\ndownlink: {send_rate_hz: 200}\n",
       "trial.yaml:2:26: downlink.send_rate_hz: 200 Hz is above the control rate 100 Hz"},
      {"log_period_s: 0.0001\n",
       "trial.yaml:1:15: log_period_s: 0.0001 s is shorter than a physics step (0.001 s of "},
      {"log_period_s: 0.0015\n",
       "trial.yaml:1:15: log_period_s: 0.0015 s is not a whole number of physics steps"},
      {"log_period_s: 1e300\n", "log_period_s: 1e+300 s is longer than the longest trial"},
      {"time_limit_s: 1e300\n", "trial.yaml:1:15: time_limit_s: 1e+300 s is longer than"},
      {"time_limit_s: 0.0001\n", "time_limit_s: 0.0001 s is shorter than a physics step"},
      {"linger_s: 1e300\n", "linger_s: 1e+300 s is longer than"},
      {"video: {enabled: true, fps: 1000}\ncontrol: {rate_hz: 500}\nscene: {stage: STAGE}\n",
       "video.fps: 1000 frames per second is above the physics rate 500 Hz"},
      {"video: {width: 100000, height: 2}\n", "video: width and height must be even and 2..8192"},
      {"control: {rate_hz: 100}\ndemonstration_period_s: 0.001\n",
       "trial.yaml:2:25: demonstration_period_s: 0.001 s is shorter than a control tick (0.01 s)"},
      // the default rate against a coarser stage: the message says which rate is at fault
      {"scene: {stage: STAGE}\n",
       "trial.yaml:1:1: control.rate_hz: 1000 Hz (the default) is above the physics rate 500 Hz "
       "of STAGE (timestep 0.002 s)"},
  };
  // a stage stepped at 500 Hz: the project stage with another timestep
  const std::filesystem::path dir = testing::MakeTempDir("trial_rates");
  std::string stage = core::ReadFile(testing::SourceDir() / "scenes/workcell.xml");
  const std::string from = "timestep=\"0.001\"";
  ASSERT_NE(stage.find(from), std::string::npos);
  stage.replace(stage.find(from), from.size(), "timestep=\"0.002\"");
  const std::filesystem::path stage_file = dir / "stage_500hz.xml";
  core::WriteFileAtomically(stage_file, stage);
  for (auto [text, expected] : cases) {
    for (std::string* s : {&text, &expected}) {
      for (std::size_t at; (at = s->find("STAGE")) != std::string::npos;) {
        s->replace(at, 5, stage_file.string());
      }
    }
    const std::string message = ErrorOf(text);
    EXPECT_NE(message.find(expected), std::string::npos)
        << "config:\n"
        << text << "message: " << message << "\nexpected to contain: " << expected;
  }
  // what the loop honours passes: rates dividing the physics rate, periods of whole steps
  const TrialOptions o = Parse(
      "control: {rate_hz: 250}\nuplink: {send_rate_hz: 250}\ndownlink: {send_rate_hz: 30}\n"
      "log_period_s: 0.004\nvideo: {enabled: true, fps: 1000}\ndemonstration_period_s: 0.004\n");
  EXPECT_DOUBLE_EQ(o.control_rate_hz, 250);
  EXPECT_NO_THROW(Parse("control: {rate_hz: 333.33333333333333}\n"));
}

TEST(TrialConfigTest, SeedsAreAny64BitUnsignedInteger) {
  EXPECT_EQ(Parse("seed: 18446744073709551615\n").seed, 18446744073709551615ull);
  const TrialOptions o = Parse("seed: 4000000000\n");
  EXPECT_EQ(o.seed, 4000000000ull);
  const std::string resolved = ResolvedConfigYaml(o);
  EXPECT_NE(resolved.find("seed: 4000000000"), std::string::npos) << resolved;
  EXPECT_EQ(Parse(resolved).seed, 4000000000ull);
  EXPECT_EQ(ResolvedConfigYaml(Parse(ResolvedConfigYaml(Parse("seed: 18446744073709551615\n")))),
            ResolvedConfigYaml(Parse("seed: 18446744073709551615\n")));
}

TEST(TrialConfigTest, RelativePathsAreRelativeToTheConfigsFolder) {
  const std::filesystem::path dir = testing::MakeTempDir("trial_paths");
  std::filesystem::create_directories(dir / "configs");
  // the parse reads the stage's physics timestep (the rates are bounded by it)
  std::filesystem::copy_file(testing::SourceDir() / "scenes/workcell.xml",
                             dir / "configs" / "stage.xml");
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
