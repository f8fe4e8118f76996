// The assistance engine in full teleoperation trials: every mode's example config completes its
// task, shared and autonomous control reach the actual handle when the operator misperceives the
// valve, mode switches complete the task without a torque step, and runs are deterministic.
#include <gtest/gtest.h>

#include <fstream>
#include <numbers>
#include <sstream>
#include <tuple>

#include "teleassist/assist/registry.hpp"
#include "teleassist/core/atomic_file.hpp"
#include "teleassist/core/config.hpp"
#include "teleassist/experiments/trial.hpp"
#include "teleassist/teleop/packets.hpp"
#include "testing.hpp"

namespace teleassist::experiments {
namespace {

namespace fs = std::filesystem;

constexpr double kDeg = std::numbers::pi / 180.0;

fs::path OutDir(const std::string& name) {
  return fs::temp_directory_path() / ("teleassist_assist_trial_" + name);
}

TrialOptions Example(const std::string& config) {
  TrialOptions o = LoadTrialConfig(testing::SourceDir() / "configs" / config, testing::SourceDir());
  o.quiet = true;
  return o;
}

// The example with the scripted operator the tests below were written against: today's default
// (insisting, speed timing) with the imprecision the examples had before they took a person of
// the population (issue 20): end-point scatter 2 mm, tremor 0.5 mm RMS, speed variation 0.1.
TrialOptions WithScriptedOperator(TrialOptions o) {
  const operators::ScriptedOptions config = o.scripted;
  o.population.enabled = false;
  o.scripted = operators::ScriptedOptions{};
  o.scripted.task = config.task;
  o.scripted.open_angle_rad = config.open_angle_rad;
  o.scripted.perception = config.perception;
  o.scripted.schedule = config.schedule;
  o.scripted.imprecision.endpoint_scatter_m = 0.002;
  o.scripted.imprecision.tremor_rms_m = 0.0005;
  o.scripted.imprecision.speed_variation = 0.1;
  return o;
}

std::string Text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// the time of the first `event` in events.csv, −1 when there is none
double FirstEvent(const fs::path& dir, const std::string& event) {
  std::ifstream in(dir / "events.csv");
  std::string line;
  while (std::getline(in, line)) {
    if (line.find("," + event + ",") != std::string::npos) return std::stod(line);
  }
  return -1.0;
}

class ExampleConfig : public ::testing::TestWithParam<const char*> {};

// every mode's example config (dc is the baseline of the tests below)
TEST_P(ExampleConfig, CompletesItsTask) {
  const std::string config = GetParam();
  const TrialResult r = RunTrial(Example(config), OutDir(config));
  EXPECT_TRUE(r.success) << config << ": end error " << r.end_error_m << " m, valve "
                         << r.final_valve_angle_rad << " rad";
  EXPECT_EQ(r.fallback_ticks, 0) << config;
  EXPECT_EQ(r.mujoco_warnings, 0) << config;
}

INSTANTIATE_TEST_SUITE_P(Modes, ExampleConfig,
                         ::testing::Values("valve_sc.yaml", "valve_ac.yaml", "valve_blend.yaml",
                                           "valve_vfc.yaml", "target_sc.yaml", "target_ac.yaml",
                                           "target_blend.yaml", "target_vfc.yaml"),
                         [](const auto& param_info) {
                           std::string name = param_info.param;
                           return name.substr(0, name.find('.'));
                         });

// The environmental difference of the paper: the operator believes the valve 30° further turned
// than it is, under a 1 s one-way delay, and does the task from that belief without correcting
// from the video (max_corrections 0, as an operator replaying their own scene would).
TrialOptions Misperceived(const std::string& mode) {
  TrialOptions o = WithScriptedOperator(Example("valve_misperceived.yaml"));
  o.scripted.max_corrections = 0;
  o.assistance = Example("valve_" + mode + ".yaml").assistance;
  o.name = "misperceived_" + mode;
  return o;
}

TEST(AssistTrial, SharedAndAutonomousControlReachTheActualHandleDirectControlMisses) {
  const TrialResult dc = RunTrial(Misperceived("dc"), OutDir("mis_dc"));
  const TrialResult sc = RunTrial(Misperceived("sc"), OutDir("mis_sc"));
  const TrialResult ac = RunTrial(Misperceived("ac"), OutDir("mis_ac"));
  // direct control: the first close misses the handle by centimetres
  const double miss = FirstEvent(OutDir("mis_dc"), "grasp_miss");
  ASSERT_GE(miss, 0.0);
  EXPECT_GT(FirstEvent(OutDir("mis_dc"), "grasp"), miss) << "DC grasped before its first miss";
  // shared control corrects toward the sensed handle: the first close grasps
  EXPECT_LT(FirstEvent(OutDir("mis_sc"), "grasp_miss"), 0.0);
  EXPECT_EQ(sc.grasps, 1);
  EXPECT_TRUE(sc.success);
  EXPECT_TRUE(ac.success);
  EXPECT_EQ(ac.grasps, 1);
  // and both finish well before direct control, which needs a failed attempt first
  ASSERT_TRUE(dc.success);
  EXPECT_LT(sc.completion_time_s, 0.6 * dc.completion_time_s);
  EXPECT_LT(ac.completion_time_s, 0.6 * dc.completion_time_s);
}

// A demonstration recorded under direct control without delay with the valve at `angle_deg`, in
// out folder `name` (its demonstration.csv is what a recorded operator replays)
fs::path RecordValveDemonstration(double angle_deg, const std::string& name) {
  TrialOptions record = Example("valve_dc.yaml");
  record.valve_angle_rad = angle_deg * kDeg;
  record.compose.workcell.valve_angle = record.valve_angle_rad;
  record.demonstration_period_s = 0.1;
  record.uplink = record.downlink = delay::ChannelOptions{};
  EXPECT_TRUE(RunTrial(record, OutDir(name)).success) << name;
  return OutDir(name) / "demonstration.csv";
}

// The same difference for the recorded operator: a demonstration recorded with the valve at
// 112.5° replayed while the valve stands at 82.5° (the paper's replay of demonstration d in
// configuration c). The recording cannot correct: under DC its close lands 9 cm from the handle and
// the arc it then sweeps with the closed gripper passes the handle without picking it up (the
// grasp engages only while the fingers close, grasp_window_s); SC and AC open the valve.
TEST(AssistTrial, RecordedOperatorInAValve30DegreesOffMissesUnderDirectControlOnly) {
  const fs::path recording = RecordValveDemonstration(112.5, "recorded_source");
  const auto replay = [&](const std::string& mode) {
    TrialOptions o = Example("valve_" + mode + ".yaml");
    o.valve_angle_rad = 82.5 * kDeg;
    o.compose.workcell.valve_angle = o.valve_angle_rad;
    o.operator_kind = OperatorKind::kRecorded;
    o.recorded.file = recording;
    o.recorded.start_s = 0.5;
    o.uplink.delay_s = o.downlink.delay_s = 1.0;
    o.time_limit_s = 30.0;
    return RunTrial(o, OutDir("recorded_" + mode));
  };
  const TrialResult dc = replay("dc");
  EXPECT_FALSE(dc.success);
  EXPECT_EQ(dc.grasps, 0);
  EXPECT_GT(FirstEvent(OutDir("recorded_dc"), "grasp_miss"), 0.0);
  for (const std::string mode : {"sc", "ac"}) {
    const TrialResult r = replay(mode);
    EXPECT_TRUE(r.success) << mode;
    EXPECT_EQ(r.grasps, 1) << mode;
  }
}

// A model's reference at the edge of the remote arm's reach: the paper's shared control replaying a
// demonstration recorded at 180° in a valve at 22.5° (a Table I pair) pulls the hand to where the
// elbow straightens. The trial's singularity damping (control.remote_tracker.sigma_min 0.01)
// keeps the arm on the task; the library's 1e-4 never engages and the undamped task-space inertia
// whipped the hand to 1.5 m height with thousands of saturated steps (the test can tell).
TEST(AssistTrial, ReferenceAtTheEdgeOfTheReachDoesNotWhipTheArm) {
  const fs::path recording = RecordValveDemonstration(180.0, "edge_source");
  const auto replay = [&](double sigma_min, const std::string& name) {
    TrialOptions o = Example("valve_sc.yaml");
    // the paper's GMR reference: its two static frames (models/tp_hsmm/valve_paper.json), the
    // plain product and Eq. (7)'s responsibilities
    o.assistance.models[0].model = testing::SourceDir() / "models/tp_hsmm/valve_paper.json";
    const int sc = assist::FindPolicy("sc");
    const core::ConfigNode paper = core::ConfigNode::Parse("{responsibility: input}", "test.yaml");
    o.assistance.frame_weighting = hsmm::FrameWeighting::kProduct;
    o.assistance.policies[static_cast<std::size_t>(sc)] =
        assist::Policies()[static_cast<std::size_t>(sc)].parse(&paper);
    o.valve_angle_rad = 22.5 * kDeg;
    o.compose.workcell.valve_angle = o.valve_angle_rad;
    o.operator_kind = OperatorKind::kRecorded;
    o.recorded.file = recording;
    o.uplink = o.downlink = delay::ChannelOptions{};
    o.time_limit_s = 12.0;
    o.remote_tracker.sigma_min = o.remote_tracker.damping = sigma_min;
    return RunTrial(o, OutDir(name));
  };
  const TrialResult damped = replay(0.01, "edge_damped");
  EXPECT_EQ(damped.saturated_steps, 0);
  const TrialResult undamped = replay(1e-4, "edge_undamped");
  EXPECT_GT(undamped.saturated_steps, 100);
}

// The target offset of the paper's environmental difference: the operator believes the target
// 5 cm to the side of where it is, under a 1 s delay, and does not correct (max_corrections 0).
// Direct control reaches the target only after the operator's closed loop has crept there
// (23-30 s on seeds 1-5); shared and autonomous control adapt to the sensed target and insert at
// the first attempt; autonomous control, which ignores the operator's imprecision, is the same on
// every seed.
TEST(AssistTrial, TargetOffsetFiveCentimetresIsCorrectedBySharedAndAutonomousControl) {
  const auto run = [](const std::string& mode, std::uint64_t seed) {
    TrialOptions o = WithScriptedOperator(Example("target_" + mode + ".yaml"));
    o.scripted.perception.target_position = Eigen::Vector3d(0.0, 0.05, 0.0);
    o.scripted.max_corrections = 0;
    o.uplink.delay_s = o.downlink.delay_s = 1.0;
    o.seed = seed;
    o.name = "target_offset_" + mode + std::to_string(seed);
    return RunTrial(o, OutDir(o.name));
  };
  const TrialResult dc = run("dc", 1);
  ASSERT_TRUE(dc.success);
  for (const std::string mode : {"sc", "ac"}) {
    const TrialResult a = run(mode, 1), b = run(mode, 2);
    EXPECT_TRUE(a.success && b.success) << mode;
    EXPECT_LT(a.completion_time_s, 0.7 * dc.completion_time_s) << mode;
    if (mode == "ac") {
      EXPECT_EQ(a.completion_time_s, b.completion_time_s);  // seed-free
    }
  }
}

// Modes by registry: the scripted operator's schedule names `blend`, a registered mode beyond the
// paper's four (teleop::Mode), by name; the uplink carries its registry index and the engine
// switches on the operator's request, after the approach; the trial completes in blend.
TEST(AssistTrial, OperatorRequestsARegisteredModeBeyondThePapersFourThroughTheUplink) {
  const int blend = assist::FindPolicy("blend");
  ASSERT_GE(blend, teleop::kNumModes);
  TrialOptions o =
      LoadTrialConfig(testing::SourceDir() / "configs" / "valve_blend.yaml", testing::SourceDir(),
                      {{"assistance.mode", "dc"},
                       {"operator.scripted.schedule", "[{after: approach, mode: blend}]"}});
  o.quiet = true;
  const fs::path dir = OutDir("request_blend");
  const TrialResult r = RunTrial(o, dir);
  EXPECT_TRUE(r.success);
  EXPECT_EQ(r.mode_switches, 1);
  const std::string events = Text(dir / "events.csv");
  EXPECT_NE(events.find(",mode," + std::to_string(blend) + ",blend (operator request; from dc)"),
            std::string::npos)
      << events;
  // the trajectory: direct control (mode 0) first, blend (its registry index) at the end
  std::ifstream in(dir / "trajectory.csv");
  std::string header, line, first, last;
  std::getline(in, header);
  std::getline(in, first);
  while (std::getline(in, line)) last = line;
  const auto column = [&](const std::string& row, const std::string& name) {
    std::stringstream h(header), v(row);
    std::string key, value;
    while (std::getline(h, key, ',') && std::getline(v, value, ',')) {
      if (key == name) return value;
    }
    return std::string("missing");
  };
  EXPECT_EQ(column(first, "mode"), "0");
  EXPECT_EQ(column(last, "mode"), std::to_string(blend));
}

TrialOptions Switching(const std::vector<assist::ScheduledSwitch>& schedule, double blend_s) {
  TrialOptions o = WithScriptedOperator(Example("valve_ac.yaml"));
  o.assistance.mode = "dc";
  o.assistance.schedule = schedule;
  o.assistance.blend_s = blend_s;
  return o;
}

TEST(AssistTrial, DirectToAutonomousMidTaskCompletesTheTask) {
  const TrialResult r = RunTrial(Switching({{6.0, "ac"}}, 0.5), OutDir("dc_to_ac"));
  EXPECT_TRUE(r.success);
  EXPECT_EQ(r.mode_switches, 1);
  EXPECT_EQ(r.grasps, 1);
}

// Stated bound: across a blended switch no remote joint torque changes by more than 5 % of its
// limit between two control ticks (autonomous control's own plan steps reach about 5 %; an
// unblended switch out of a grasped AC stint jumps by 18 %).
constexpr double kMaxTorqueStepFraction = 0.05;

TEST(AssistTrial, AutonomousBackToDirectReturnsToTheOperatorWithoutATorqueJump) {
  const std::vector<assist::ScheduledSwitch> schedule = {{3.0, "ac"}, {12.0, "dc"}};
  const TrialResult blended = RunTrial(Switching(schedule, 0.5), OutDir("ac_to_dc"));
  EXPECT_TRUE(blended.success);
  EXPECT_EQ(blended.mode_switches, 2);
  EXPECT_LE(blended.max_torque_step_fraction, kMaxTorqueStepFraction);
  // the bound is not met without the blend: the test can tell
  const TrialResult abrupt = RunTrial(Switching(schedule, 0.0), OutDir("ac_to_dc_abrupt"));
  EXPECT_GT(abrupt.max_torque_step_fraction, kMaxTorqueStepFraction);
}

// Task recognition across tasks: the engine holds both task models and is told the wrong task at
// the start; the operator's stream names the right one. Stated bound: within 4 s of the start
// (both tasks leave the same rest pose; the paths part after about 2.5 s).
constexpr double kRecognitionBound_s = 4.0;

TrialOptions Mislabelled(const std::string& config, const std::string& wrong_task) {
  TrialOptions o = Example(config);
  const TrialOptions valve = Example("valve_sc.yaml"), target = Example("target_sc.yaml");
  o.assistance.models = {valve.assistance.models[0], target.assistance.models[0]};
  for (auto& m : o.assistance.models) m.phase_model.clear();
  o.assistance.recognize_task = true;
  o.assistance.start_task = wrong_task;
  return o;
}

TEST(AssistTrial, MislabelledTaskIsRecognisedFromTheOperatorStream) {
  for (const auto& [config, wrong, right] :
       {std::tuple{"target_sc.yaml", "valve", 1}, std::tuple{"valve_sc.yaml", "target", 0}}) {
    const fs::path dir = OutDir(std::string("recognition_") + wrong);
    const TrialResult r = RunTrial(Mislabelled(config, wrong), dir);
    EXPECT_TRUE(r.success) << config;
    const double t = FirstEvent(dir, "task");
    ASSERT_GE(t, 0.0) << config << ": the task was never changed";
    EXPECT_LE(t, kRecognitionBound_s) << config;
    // and it stays recognised: the last logged row names the right task
    std::ifstream in(dir / "trajectory.csv");
    std::string header, line, last;
    std::getline(in, header);
    while (std::getline(in, line)) last = line;
    const auto column = [&](const std::string& name) {
      std::stringstream h(header), v(last);
      std::string key, value;
      while (std::getline(h, key, ',') && std::getline(v, value, ',')) {
        if (key == name) return std::stod(value);
      }
      return -1.0;
    };
    EXPECT_EQ(column("task"), right) << config;
    EXPECT_GT(column("p_task_" + std::to_string(right)), 0.99) << config;
  }
}

class Deterministic : public ::testing::TestWithParam<const char*> {};

// Same config and seed: byte-identical logs (each file present and not empty, so that two missing
// files cannot pass as equal); another seed (the operator's imprecision) gives another trajectory,
// so the comparison can tell runs apart.
TEST_P(Deterministic, SameConfigAndSeedGiveIdenticalLogs) {
  const std::string config = GetParam();
  TrialOptions o = Example(config);
  o.time_limit_s = 8.0;
  // folders of their own: ctest runs the modes' tests in parallel
  const fs::path a = OutDir("det_a_" + config), b = OutDir("det_b_" + config);
  const fs::path c = OutDir("det_c_" + config);
  RunTrial(o, a);
  RunTrial(o, b);
  for (const char* file : {"trajectory.csv", "events.csv", "metrics.json"}) {
    ASSERT_TRUE(fs::exists(a / file) && fs::exists(b / file)) << config << " " << file;
    EXPECT_FALSE(Text(a / file).empty()) << config << " " << file;
    EXPECT_EQ(Text(a / file), Text(b / file)) << config << " " << file;
  }
  TrialOptions other = o;
  other.seed = o.seed + 1;
  RunTrial(other, c);
  ASSERT_TRUE(fs::exists(c / "trajectory.csv")) << config;
  EXPECT_NE(Text(c / "trajectory.csv"), Text(a / "trajectory.csv"))
      << config << ": another seed gave the same trajectory";
}

INSTANTIATE_TEST_SUITE_P(Modes, Deterministic,
                         ::testing::Values("valve_sc.yaml", "valve_ac.yaml", "valve_blend.yaml"),
                         [](const auto& param_info) {
                           std::string name = param_info.param;
                           return name.substr(0, name.find('.'));
                         });

}  // namespace
}  // namespace teleassist::experiments
