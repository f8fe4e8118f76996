// Teleoperation trials in the full simulation: scripted and recorded operators, delay, grasp,
// determinism, video, divergence.
#include "teleassist/experiments/trial.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <regex>

#include "teleassist/core/atomic_file.hpp"
#include "teleassist/core/config.hpp"
#include "teleassist/core/csv.hpp"
#include "teleassist/core/error.hpp"
#include "teleassist/hsmm/demonstration_io.hpp"
#include "teleassist/operators/recorded_operator.hpp"
#include "testing.hpp"

namespace teleassist::experiments {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TrialOptions Config(const std::string& yaml) {
  TrialOptions o =
      ParseTrialConfig(core::ConfigNode::Parse(yaml, "trial.yaml"), testing::SourceDir());
  o.quiet = true;
  return o;
}

struct Events {
  std::vector<double> t, value;
  std::vector<std::string> name, detail;
  int Count(const std::string& event) const {
    return static_cast<int>(std::count(name.begin(), name.end(), event));
  }
  int First(const std::string& event) const {
    for (std::size_t i = 0; i < name.size(); ++i) {
      if (name[i] == event) return static_cast<int>(i);
    }
    return -1;
  }
};

Events ReadEvents(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "t,event,value,detail");
  Events e;
  while (std::getline(in, line)) {
    std::stringstream s(line);
    std::string t, name, value, detail;
    std::getline(s, t, ',');
    std::getline(s, name, ',');
    std::getline(s, value, ',');
    std::getline(s, detail);
    e.t.push_back(std::stod(t));
    e.name.push_back(name);
    e.value.push_back(std::stod(value));
    e.detail.push_back(detail);
  }
  return e;
}

nlohmann::json Metrics(const std::filesystem::path& dir) {
  return nlohmann::json::parse(core::ReadFile(dir / "metrics.json"));
}

constexpr const char* kValve = "task: {kind: valve, valve_angle_deg: 90}\ntime_limit_s: 40\n";
constexpr const char* kTarget = "task: {kind: target}\ntime_limit_s: 30\n";

std::string WithDelay(const std::string& base, double delay_s) {
  return base + "uplink: {delay_s: " + std::to_string(delay_s) +
         "}\ndownlink: {delay_s: " + std::to_string(delay_s) + "}\n";
}

TEST(TrialTest, ScriptedOperatorOpensTheValveInDirectControl) {
  const std::filesystem::path dir = testing::MakeTempDir("trial_valve");
  TrialOptions o = Config(kValve);
  o.linger_s = 4.0;  // long enough for the operator to release and retreat
  const TrialResult r = RunTrial(o, dir);
  EXPECT_TRUE(r.success);
  EXPECT_EQ(r.grasps, 1);
  EXPECT_EQ(r.releases, 1);
  // human-like pace without delay (the operator model's strokes; issue 8 asks 10–15 s)
  EXPECT_GT(r.completion_time_s, 8.0);
  EXPECT_LT(r.completion_time_s, 20.0);
  EXPECT_LE(r.final_valve_angle_rad, 5 * kDeg);
  EXPECT_EQ(r.mujoco_warnings, 0);
  EXPECT_LE(r.max_torque_fraction, 1.0);
  for (const char* file : {"trajectory.csv", "events.csv", "metrics.json", "config.yaml",
                           "manifest.json", "scene.xml"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / file)) << file;
  }
  const nlohmann::json m = Metrics(dir);
  EXPECT_TRUE(m["success"].get<bool>());
  EXPECT_TRUE(m["complete"].get<bool>());
  EXPECT_DOUBLE_EQ(m["completion_time_s"].get<double>(), r.completion_time_s);
  // the resolved config reproduces the trial's options
  const TrialOptions again = LoadTrialConfig(dir / "config.yaml", testing::SourceDir());
  EXPECT_EQ(ResolvedConfigYaml(again), core::ReadFile(dir / "config.yaml"));
}

// The joint-speed metric against the logged joint speeds of every control tick and Baxter's
// published limits (docs BAXTER.md: 1.5 rad/s s0–e1, 4 rad/s w0–w2; the tracker does not enforce
// them, the metric says how far a trial went past them).
TEST(TrialTest, JointSpeedMetricIsThePeakOverTheLogAgainstThePublishedLimits) {
  const std::filesystem::path dir = testing::MakeTempDir("trial_speed");
  TrialOptions o = Config(kValve);
  o.time_limit_s = 3.0;
  o.log_period_s = 0.001;  // every control tick
  const TrialResult r = RunTrial(o, dir);
  const double limit[7] = {1.5, 1.5, 1.5, 1.5, 4.0, 4.0, 4.0};
  const char* joint[7] = {"s0", "s1", "e0", "e1", "w0", "w1", "w2"};
  const core::CsvTable log = core::ReadCsv(dir / "trajectory.csv");
  Eigen::MatrixXd fraction(log.values.rows(), 7);
  for (int i = 0; i < 7; ++i) {
    fraction.col(i) = log.Column(std::string("remote_") + joint[i] + "_qd").cwiseAbs() / limit[i];
  }
  const Eigen::VectorXd tick = fraction.rowwise().maxCoeff();
  const double peak = tick.maxCoeff();
  const long over = (tick.array() > 1.0).count();
  EXPECT_NEAR(r.max_joint_speed_fraction, peak, 1e-9);
  EXPECT_EQ(r.over_speed_ticks, over);
  EXPECT_GT(peak, 0.1);
  const nlohmann::json m = Metrics(dir);
  EXPECT_DOUBLE_EQ(m["max_joint_speed_fraction"].get<double>(), r.max_joint_speed_fraction);
  EXPECT_EQ(m["over_speed_ticks"].get<long>(), r.over_speed_ticks);
}

// Shared control on the valve runs the elbow past its published speed on the approach; the
// tracker's speed brake (remote_tracker.speed_limit_fraction 0.9) keeps every joint under its
// limit, and the task still completes.
TEST(TrialTest, SpeedBrakeKeepsSharedControlUnderThePublishedJointSpeeds) {
  const std::filesystem::path source = testing::SourceDir();
  for (const double fraction : {0.0, 0.9}) {
    const std::filesystem::path dir = testing::MakeTempDir("trial_speed_brake");
    TrialOptions o = LoadTrialConfig(source / "configs" / "valve_sc.yaml", source);
    o.remote_tracker.speed_limit_fraction = fraction;
    const TrialResult r = RunTrial(o, dir);
    EXPECT_TRUE(r.success) << fraction;
    if (fraction == 0.0) {
      EXPECT_GT(r.max_joint_speed_fraction, 1.05);
      EXPECT_GT(r.over_speed_ticks, 0);
    } else {
      EXPECT_LT(r.max_joint_speed_fraction, 1.0);
      EXPECT_EQ(r.over_speed_ticks, 0);
    }
  }
}

TEST(TrialTest, GraspEngagesWithoutAJumpAndTheValveFollowsTheHand) {
  const std::filesystem::path dir = testing::MakeTempDir("trial_grasp");
  TrialOptions o = Config(kValve);
  o.log_period_s = 0.001;  // every physics step around the grasp
  RunTrial(o, dir);
  const Events events = ReadEvents(dir / "events.csv");
  const int grasp = events.First("grasp");
  ASSERT_GE(grasp, 0);
  EXPECT_LE(events.value[grasp], o.grasp_tolerance_m);
  const core::CsvTable traj = core::ReadCsv(dir / "trajectory.csv");
  const Eigen::VectorXd t = traj.Column("t");
  const Eigen::VectorXd grasped = traj.Column("grasped");
  int k = 0;
  while (k < t.size() && grasped(k) == 0) ++k;
  ASSERT_LT(k + 200, t.size());
  // no jump: the hand moves no more in the 10 steps after the weld engages than before it
  const auto hand = [&](int row) {
    return Eigen::Vector3d(traj.Column("ee_x")(row), traj.Column("ee_y")(row),
                           traj.Column("ee_z")(row));
  };
  const double before = (hand(k) - hand(k - 10)).norm();
  const double after = (hand(k + 10) - hand(k)).norm();
  constexpr double kNoJumpM = 1e-3;  // 10 ms of a slow reach: well under a millimetre
  EXPECT_LT(after, kNoJumpM) << "before " << before;
  // while grasped the hand stays on the handle's circle: the valve turns because the arm does
  const Eigen::VectorXd angle = traj.Column("valve_angle");
  int last = k;
  while (last + 1 < t.size() && grasped(last + 1) == 1) ++last;
  EXPECT_GT(angle(k) - angle(last), 60 * kDeg);  // turned from 90° toward 0
}

TEST(TrialTest, ScriptedOperatorReachesTheTarget) {
  const std::filesystem::path dir = testing::MakeTempDir("trial_target");
  const TrialResult r = RunTrial(Config(kTarget), dir);
  EXPECT_TRUE(r.success);
  EXPECT_GT(r.completion_time_s, 3.0);
  EXPECT_LT(r.completion_time_s, 12.0);
  EXPECT_LT(r.end_error_m, 0.01);
  EXPECT_EQ(r.mujoco_warnings, 0);
}

TEST(TrialTest, CompletionTimeGrowsWithDelay) {
  double previous = 0.0;
  for (const double delay : {0.0, 0.5, 1.0, 2.0}) {
    const std::filesystem::path dir = testing::MakeTempDir("trial_delay");
    TrialOptions o = Config(WithDelay(kTarget, delay));
    o.time_limit_s = 40;
    const TrialResult r = RunTrial(o, dir);
    ASSERT_TRUE(r.success) << "delay " << delay;
    EXPECT_GT(r.completion_time_s, previous + delay) << "delay " << delay;
    EXPECT_NEAR(r.uplink.mean_age_s(), delay, 0.011) << "age = delay + up to one tick";
    previous = r.completion_time_s;
  }
}

// what a person would see with a 30° wrong belief of the valve angle and no assistance: the first
// reach aims at the wrong handle position (a chord 2·0.175·sin 15° = 9.1 cm away), the gripper
// closes on nothing, the operator looks again at the delayed view (its belief error halves:
// relearn_factor 0.5) and tries again, 4.6 cm, 2.3 cm, until a grasp holds within 2 cm.
// Then it turns along its still 3.75° wrong arc; the grasp weld keeps the hand on the real one, and
// the operator, seeing the valve short of open, turns on until it is.
TEST(TrialTest, MisperceivedValveFirstMissesThenCorrectsFromTheDelayedView) {
  const std::filesystem::path dir = testing::MakeTempDir("trial_misperceived");
  TrialOptions o = Config(WithDelay(kValve, 0.5) +
                          "operator: {scripted: {perception: {valve_angle_deg: 30}}}\n");
  o.time_limit_s = 45;
  const TrialResult r = RunTrial(o, dir);
  const Events events = ReadEvents(dir / "events.csv");
  std::vector<double> misses;
  for (std::size_t i = 0; i < events.name.size(); ++i) {
    if (events.name[i] == "grasp_miss") misses.push_back(events.value[i]);
  }
  ASSERT_EQ(misses.size(), 3u);
  constexpr double kReachErrorM = 0.005;  // tracking error of a docked reach (mm) plus the lag
  double expected = 2 * 0.175 * std::sin(15 * kDeg);
  for (const double miss : misses) {
    EXPECT_NEAR(miss, expected, kReachErrorM);
    expected = 2 * 0.175 * std::sin(std::asin(expected / 0.35) / 2);  // the belief error halves
  }
  EXPECT_EQ(r.operator_failed_attempts, 3);
  const int grasp = events.First("grasp");
  ASSERT_GE(grasp, 0);
  EXPECT_LE(events.value[grasp], o.grasp_tolerance_m);
  EXPECT_GT(events.t[grasp], events.t[events.First("grasp_miss")]);
  EXPECT_TRUE(r.success);
  std::printf(
      "misperceived valve, DC, 0.5 s delay: misses at %.1f, %.1f, %.1f cm, grasp at %.1f s "
      "(%.1f cm), %s, final valve angle %.1f deg\n",
      100 * misses[0], 100 * misses[1], 100 * misses[2], events.t[grasp], 100 * events.value[grasp],
      r.success ? "opened" : "not opened", r.final_valve_angle_rad / kDeg);
}

TEST(TrialTest, SameConfigAndSeedGiveByteIdenticalFiles) {
  const std::string text = std::string(kTarget) +
                           "uplink: {delay_s: 0.3, jitter_s: 0.05, loss: 0.1}\n"
                           "downlink: {delay_s: 0.3, jitter_s: 0.05, in_order: false}\n"
                           "operator: {scripted: {imprecision: {tremor_rms_m: 0.001, "
                           "endpoint_scatter_m: 0.003, speed_variation: 0.2}}}\n";
  const std::filesystem::path a = testing::MakeTempDir("trial_det_a");
  const std::filesystem::path b = testing::MakeTempDir("trial_det_b");
  const std::filesystem::path c = testing::MakeTempDir("trial_det_c");
  TrialOptions o = Config(text);
  o.time_limit_s = 8;
  RunTrial(o, a);
  RunTrial(o, b);
  for (const char* file :
       {"trajectory.csv", "events.csv", "metrics.json", "config.yaml", "manifest.json"}) {
    EXPECT_EQ(core::ReadFile(a / file), core::ReadFile(b / file)) << file;
  }
  o.seed = 2;
  RunTrial(o, c);
  EXPECT_NE(core::ReadFile(a / "trajectory.csv"), core::ReadFile(c / "trajectory.csv"));
}

TEST(TrialTest, VideoHasOneFramePerPeriod) {
  const std::filesystem::path dir = testing::MakeTempDir("trial_video");
  TrialOptions o =
      Config(std::string(kTarget) +
             "video: {enabled: true, width: 160, height: 120, fps: 10, png_frames: true}\n");
  o.time_limit_s = 1.0;
  const TrialResult r = RunTrial(o, dir);
  EXPECT_EQ(r.video_frames, 11);  // t = 0, 0.1, ..., 1.0
  const std::string command =
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
      "stream=nb_read_frames -of csv=p=0 '" +
      (dir / "video.mp4").string() + "' > '" + (dir / "count").string() + "'";
  ASSERT_EQ(std::system(command.c_str()), 0);
  EXPECT_EQ(std::stoi(core::ReadFile(dir / "count")), 11);
  EXPECT_TRUE(std::filesystem::exists(dir / "frames" / "000010.png"));
}

// the real Baxter recordings replay through the master arm: the inverse clutch map drives the left
// arm, the uplink carries it, and the remote grasp point follows the recorded path
TEST(TrialTest, RealRecordingReplaysThroughTheMasterArm) {
  const std::filesystem::path file = testing::ValveDataDir() / "demo_1.csv";
  const std::filesystem::path dir = testing::MakeTempDir("trial_replay");
  TrialOptions o = Config(
      "task: {kind: valve, valve_angle_deg: 180}\noperator: {kind: recorded, "
      "recorded: {file: '" +
      file.string() +
      "', start_s: 1.0}}\n"
      "time_limit_s: 21\nreference: '" +
      file.string() + "'\n");
  const TrialResult r = RunTrial(o, dir);
  // master impedance lag + remote LQR lag on a hand moving up to ~0.3 m/s
  constexpr double kReplayRmseM = 0.03;
  EXPECT_GE(r.trajectory_rmse_m, 0.0);
  EXPECT_LT(r.trajectory_rmse_m, kReplayRmseM);
  EXPECT_EQ(r.mujoco_warnings, 0);
}

TEST(TrialTest, StartPoseOutsideTheJointLimitsIsAConfigError) {
  TrialOptions o =
      Config(std::string(kTarget) + "control: {remote_q0: [0.4, -0.6, 0.1, 1.4, 0.7, 1.2, 3.5]}\n");
  try {
    RunTrial(o, testing::MakeTempDir("trial_limits"));
    FAIL() << "expected a ConfigError";
  } catch (const core::ConfigError& e) {
    EXPECT_EQ(
        std::string(e.what()),
        "trial.yaml:control.remote_q0: joint 7 = 3.5 rad is outside its limits [-3.059, 3.059]");
  }
}

TEST(TrialTest, DivergedSimulationEndsWithExit70AndIncompleteOutputs) {
  // a stage whose 0.2 s explicit step cannot integrate the arms
  const std::filesystem::path dir = testing::MakeTempDir("trial_diverge");
  std::string stage = core::ReadFile(testing::SourceDir() / "scenes" / "workcell.xml");
  stage = std::regex_replace(stage, std::regex("timestep=\"0.001\""), "timestep=\"0.2\"");
  core::WriteFileAtomically(dir / "stage.xml", stage);
  // every rate and period within what a 5 Hz physics loop honours
  TrialOptions o = Config(std::string(kTarget) + "scene: {stage: '" + (dir / "stage.xml").string() +
                          "'}\ncontrol: {rate_hz: 5}\nuplink: {send_rate_hz: 5}\n"
                          "downlink: {send_rate_hz: 5}\nlog_period_s: 0.2\n");
  o.time_limit_s = 200;
  try {
    RunTrial(o, dir / "out");
    FAIL() << "expected a divergence";
  } catch (const core::Error& e) {
    EXPECT_EQ(e.code(), core::ExitCode::kInternal);
    EXPECT_NE(std::string(e.what()).find("diverged"), std::string::npos) << e.what();
  }
  const nlohmann::json m = Metrics(dir / "out");
  EXPECT_FALSE(m["complete"].get<bool>());
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "trajectory.csv"));
  EXPECT_GE(ReadEvents(dir / "out" / "events.csv").First("divergence"), 0);
}

}  // namespace
}  // namespace teleassist::experiments

namespace teleassist::experiments {
namespace {

// `teleassist demos`: scripted demonstrations in the learner's format, loaded by the production
// loader with their frames
TEST(DemosTest, ScriptedDemonstrationsLoadWithTheirFrames) {
  const std::filesystem::path dir = testing::MakeTempDir("demos");
  const std::filesystem::path config = dir / "demos.yaml";
  core::WriteFileAtomically(config,
                            "sample_period_s: 0.1\ntrial: {time_limit_s: 20}\nconfigurations:\n"
                            "  - {kind: target, target: {position: [0.72, -0.62, -0.1]}}\n"
                            "  - {kind: target, target: {position: [0.78, -0.55, -0.1]}}\n");
  const DemosResult r = RecordDemonstrations(config, testing::SourceDir(), dir / "out", true);
  ASSERT_EQ(r.demonstrations, 2);
  const std::vector<hsmm::Demonstration> demos = hsmm::LoadDemonstrationFolder(dir / "out");
  ASSERT_EQ(demos.size(), 2u);
  const Eigen::Vector3d targets[2] = {{0.72, -0.62, -0.1}, {0.78, -0.55, -0.1}};
  for (int i = 0; i < 2; ++i) {
    const hsmm::Demonstration& d = demos[i];
    ASSERT_EQ(d.frames.size(), 1u);
    EXPECT_TRUE(testing::CompareMatrices(d.frames[0].p, targets[i], 1e-12));
    EXPECT_NEAR(d.t(1) - d.t(0), 0.1, 1e-9);
    // the tool tip ends on the target (success tolerance 1 cm)
    const Eigen::Vector3d end = d.pose.bottomRows<1>().leftCols<3>().transpose();
    EXPECT_LT((end - targets[i]).norm(), 0.01) << "demo " << i + 1;
    EXPECT_NEAR(d.t(d.size() - 1), r.completion_time_s[i] + 1.0, 0.2);  // + the linger
  }
}

// The paper's eight initial valve angles (Sec. IV: six for training, two for testing), as in
// configs/demos_valve.yaml: the scripted operator opens the valve from every one. The grip it takes
// for the end-state comfort (ScriptedOperator::ChooseFlippedGrip) and the approach through the
// mid-turn orientation keep the wrists away from their limits; the earlier grip choice drove the
// remote w0 and w2 into them from 135°, 157.5° and 180° and the valve stalled at about 0.5 rad.
TEST(DemosTest, ScriptedOperatorOpensTheValveFromThePapersEightAngles) {
  const std::filesystem::path dir = testing::MakeTempDir("demos_valve");
  const std::filesystem::path config = dir / "demos.yaml";
  const double angles_deg[] = {180, 135, 90, 45, 157.5, 112.5, 67.5, 22.5};
  std::string yaml =
      "sample_period_s: 0.1\n"
      "trial:\n  seed: 1\n  time_limit_s: 50\n  operator:\n    scripted:\n"
      "      imprecision: {endpoint_scatter_m: 0.002, tremor_rms_m: 0.0005, "
      "speed_variation: 0.1}\nconfigurations:\n";
  for (const double a : angles_deg) {
    yaml += "  - {kind: valve, valve_angle_deg: " + core::FormatNumber(a) + "}\n";
  }
  core::WriteFileAtomically(config, yaml);
  DemosResult r;
  ASSERT_NO_THROW(r = RecordDemonstrations(config, testing::SourceDir(), dir / "out", true));
  ASSERT_EQ(r.demonstrations, 8);
  ASSERT_EQ(r.completion_time_s.size(), 8u);
  // the wrist roll joints' limits (models/baxter/baxter_arm.urdf: w0, w2 at ±3.059 rad)
  constexpr double kWristLimit = 3.059;
  // at least this much range left at every logged instant, on both arms (the mirrored master
  // moves its wrist as much as the remote); the turn takes about 0.5 rad of w2 per rad of valve
  constexpr double kWristMargin = 0.5;
  for (int i = 0; i < 8; ++i) {
    const std::string name = "demo_" + std::to_string(i + 1);
    SCOPED_TRACE(name + ": " + core::FormatNumber(angles_deg[i]) + " deg");
    EXPECT_GT(r.completion_time_s[i], 0.0);
    EXPECT_LT(r.completion_time_s[i], 50.0);
    const std::filesystem::path trial = dir / "out" / "trials" / name;
    const nlohmann::json m = Metrics(trial);
    EXPECT_TRUE(m["success"].get<bool>());
    EXPECT_EQ(m["operator_failed_attempts"].get<int>(), 0);
    EXPECT_EQ(m["saturated_steps"].get<int>(), 0);
    EXPECT_LE(std::abs(m["final_valve_angle_rad"].get<double>()), 5 * kDeg);
    const core::CsvTable traj = core::ReadCsv(trial / "trajectory.csv");
    for (const char* joint : {"remote_w0_q", "remote_w2_q", "master_w0_q", "master_w2_q"}) {
      EXPECT_LT(traj.Column(joint).cwiseAbs().maxCoeff(), kWristLimit - kWristMargin) << joint;
    }
  }
  // every demonstration loads with the two valve frames (initial and open handle)
  const std::vector<hsmm::Demonstration> demos = hsmm::LoadDemonstrationFolder(dir / "out");
  ASSERT_EQ(demos.size(), 8u);
  for (const hsmm::Demonstration& d : demos) EXPECT_EQ(d.frames.size(), 2u);
}

TEST(DemosTest, BadDemosConfigNamesItsPlace) {
  const std::filesystem::path dir = testing::MakeTempDir("demos_bad");
  core::WriteFileAtomically(dir / "demos.yaml", "configurations:\n  - {kind: valve, angle: 3}\n");
  try {
    RecordDemonstrations(dir / "demos.yaml", testing::SourceDir(), dir / "out", true);
    FAIL() << "expected a ConfigError";
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("demos.yaml:2:19: unknown key"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace teleassist::experiments
