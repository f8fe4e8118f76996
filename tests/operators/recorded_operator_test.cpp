#include "teleassist/operators/recorded_operator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "teleassist/core/config.hpp"
#include "teleassist/core/error.hpp"
#include "testing.hpp"

namespace teleassist::operators {
namespace {

using testing::CompareMatrices;

// rounding of one slerp (Exp/Log on unit quaternions) and one lerp
constexpr double kExact = 1e-12;
// central differences with h = 1e-6 s inside a linear/slerp segment: rounding-limited
constexpr double kFiniteDifference = 1e-6;

double QuatDistance(const core::Quat4& a, const core::Quat4& b) {
  return core::QuatLog(core::QuatMultiply(a, core::QuatConjugate(b))).norm();
}

// three samples at t = 1, 1.5, 3 with distinct rotations, gripper and mode columns
constexpr const char* kText =
    "t,x,y,z,qw,qx,qy,qz,gripper,mode\n"
    "1.0,0.1,0.2,0.3,1,0,0,0,0,0\n"
    "# a comment line\n"
    "1.5,0.2,0.0,0.3,0.9238795325112867,0,0.3826834323650898,0,1,0\n"
    "3.0,0.2,0.0,0.6,0.7071067811865476,0.7071067811865476,0,0,1,2\n";

Recording Sample() { return ParseRecording(kText, "rec.csv"); }

std::string FormatErrorOf(const std::string& text) {
  try {
    ParseRecording(text, "rec.csv");
  } catch (const core::FileFormatError& e) {
    EXPECT_EQ(e.code(), core::ExitCode::kDataError);
    return e.what();
  }
  ADD_FAILURE() << "expected a FileFormatError for:\n" << text;
  return "";
}

std::string ConfigErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const core::ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a ConfigError";
  return "";
}

OperatorOutput StepAt(RecordedOperator* op, double t) {
  const delay::Received<teleop::DownlinkPacket> feedback;
  OperatorInput in;
  in.time = t;
  in.feedback = &feedback;
  OperatorOutput out;
  EXPECT_EQ(op->Step(in, &out), core::Status::kOk);
  return out;
}

TEST(RecordingTest, ParsesColumnsAndLines) {
  const Recording rec = Sample();
  ASSERT_EQ(rec.t.size(), 3u);
  EXPECT_EQ(rec.source, "rec.csv");
  EXPECT_EQ(rec.t[1], 1.5);
  EXPECT_TRUE(CompareMatrices(rec.pose[2].p, Eigen::Vector3d(0.2, 0.0, 0.6), 0.0));
  EXPECT_EQ(rec.gripper, (std::vector<bool>{false, true, true}));
  EXPECT_EQ(rec.mode, (std::vector<int>{0, 0, 2}));
}

TEST(RecordingTest, EveryBadFileNamesFileLineAndProblem) {
  EXPECT_EQ(FormatErrorOf("t,x,y,z,qw,qx,qy\n0,0,0,0,1,0,0\n"),
            "rec.csv:1: missing column 'qz' (header has: t, x, y, z, qw, qx, qy)");
  EXPECT_EQ(FormatErrorOf("t,x,y,z,qw,qx,qy,qz\n0,0,0,0,1,0,0,0\n1,0,abc,0,1,0,0,0\n"),
            "rec.csv:3: column 'y': not a number ('abc')");
  EXPECT_EQ(
      FormatErrorOf("t,x,y,z,qw,qx,qy,qz\n0,0,0,0,1,0,0,0\n1,0,0,0,1,0,0,0\n1,0,0,0,1,0,0,0\n"),
      "rec.csv:4: column 't': time 1 is not after the previous sample's 1 (times must "
      "increase strictly)");
  EXPECT_EQ(FormatErrorOf("t,x,y,z,qw,qx,qy,qz\n0,0,0,0,1,0,0,0\n1,0,0,0,0.9,0,0,0\n"),
            "rec.csv:3: quaternion (qw, qx, qy, qz) has norm 0.9, expected 1 (within 0.01)");
  EXPECT_EQ(FormatErrorOf("t,x,y,z,qw,qx,qy,qz,gripper\n0,0,0,0,1,0,0,0,0\n1,0,0,0,1,0,0,0,0.5\n"),
            "rec.csv:3: column 'gripper': expected 0 (open) or 1 (closed), got 0.5");
  EXPECT_EQ(FormatErrorOf("t,x,y,z,qw,qx,qy,qz,mode\n0,0,0,0,1,0,0,0,1.5\n1,0,0,0,1,0,0,0,0\n"),
            "rec.csv:2: column 'mode': expected a mode index (0 dc, 1 sc, 2 ac, 3 vfc, then the "
            "other registered modes), got 1.5");
  EXPECT_EQ(FormatErrorOf("t,x,y,z,qw,qx,qy,qz,mode\n0,0,0,0,1,0,0,0,-1\n1,0,0,0,1,0,0,0,0\n"),
            "rec.csv:2: column 'mode': expected a mode index (0 dc, 1 sc, 2 ac, 3 vfc, then the "
            "other registered modes), got -1");
  // an index beyond the modes offered: refused against the list (the trial passes the registry)
  const Recording five = ParseRecording(
      "t,x,y,z,qw,qx,qy,qz,mode\n0,0,0,0,1,0,0,0,0\n0.5,0,0,0,1,0,0,0,4\n", "rec.csv");
  EXPECT_NO_THROW(CheckRecordingModes(five, {"dc", "sc", "ac", "vfc", "blend"}));
  try {
    CheckRecordingModes(five, teleop::PaperModeNames());
    ADD_FAILURE() << "mode 4 of 4 modes accepted";
  } catch (const core::FileFormatError& e) {
    EXPECT_STREQ(e.what(),
                 "rec.csv: column 'mode': sample 2 (t = 0.5 s) requests mode 4, which is not "
                 "registered (0 dc, 1 sc, 2 ac, 3 vfc)");
  }
  EXPECT_EQ(FormatErrorOf("t,x,y,z,qw,qx,qy,qz\n0,0,0,0,1,0,0,0\n"),
            "rec.csv: 1 sample: a recording needs at least 2");
  EXPECT_EQ(FormatErrorOf("t,x,y,z,qw,qx,qy,qz\n"),
            "rec.csv: 0 samples: a recording needs at least 2");
  EXPECT_THROW(ReadRecording("/nonexistent/rec.csv"), core::MissingInputError);
}

TEST(RecordingTest, AnUnknownColumnIsAnErrorAtItsLineAndColumn) {
  // `grip` for `gripper`: was ignored, so the replay silently kept the gripper open
  EXPECT_EQ(FormatErrorOf("t,x,y,z,qw,qx,qy,qz,grip\n0,0,0,0,1,0,0,0,1\n1,0,0,0,1,0,0,0,1\n"),
            "rec.csv:1:21: unknown column 'grip' (a recording has t,x,y,z,qw,qx,qy,qz and "
            "optionally gripper, mode and dx,dy,dz,dqw,dqx,dqy,dqz (ignored))");
  // after comments and blank lines, with spaces around the names
  EXPECT_EQ(FormatErrorOf("# rec\n\nt, x, y, z, qw, qx, qy, qz,  Mode\n0,0,0,0,1,0,0,0,1\n"
                          "1,0,0,0,1,0,0,0,1\n"),
            "rec.csv:3:30: unknown column 'Mode' (a recording has t,x,y,z,qw,qx,qy,qz and "
            "optionally gripper, mode and dx,dy,dz,dqw,dqx,dqy,dqz (ignored))");
  // the demonstration format's velocity columns and the annotations are known
  const Recording rec = ParseRecording(
      "t,x,y,z,qw,qx,qy,qz,dx,dy,dz,dqw,dqx,dqy,dqz,gripper,mode\n"
      "0,0,0,0,1,0,0,0,0,0,0,0,0,0,0,1,2\n1,0,0,0,1,0,0,0,0,0,0,0,0,0,0,0,0\n",
      "rec.csv");
  EXPECT_EQ(rec.gripper, (std::vector<bool>{true, false}));
  // and the real recordings (with velocities) load
  EXPECT_NO_THROW(ReadRecording(testing::ValveDataDir() / "demo_1.csv"));
}

TEST(RecordedOperatorTest, ExactAtSamplesLinearAndSlerpBetween) {
  const Recording rec = Sample();
  RecordedOperator op;
  op.Reset(rec, {});
  for (std::size_t i = 0; i < rec.t.size(); ++i) {
    const core::Pose X = op.PoseAt(rec.t[i]);
    EXPECT_TRUE(CompareMatrices(X.p, rec.pose[i].p, 0.0)) << "sample " << i;
    EXPECT_TRUE(CompareMatrices(X.q, rec.pose[i].q, 0.0)) << "sample " << i;
  }
  // midway through the second segment: the mean position and Eigen's slerp at 1/2
  const core::Pose mid = op.PoseAt(2.25);
  EXPECT_TRUE(CompareMatrices(mid.p, 0.5 * (rec.pose[1].p + rec.pose[2].p), kExact));
  const Eigen::Quaterniond qa = core::ToEigen(rec.pose[1].q), qb = core::ToEigen(rec.pose[2].q);
  EXPECT_NEAR(QuatDistance(mid.q, core::FromEigen(qa.slerp(0.5, qb))), 0.0, kExact);
  // at a quarter: a quarter of the way, in both
  const core::Pose quarter = op.PoseAt(1.125);
  EXPECT_TRUE(CompareMatrices(quarter.p, 0.75 * rec.pose[0].p + 0.25 * rec.pose[1].p, kExact));
  EXPECT_NEAR(
      QuatDistance(
          quarter.q,
          core::FromEigen(core::ToEigen(rec.pose[0].q).slerp(0.25, core::ToEigen(rec.pose[1].q)))),
      0.0, kExact);
}

TEST(RecordedOperatorTest, TwistIsTheInterpolantsDerivative) {
  RecordedOperator op;
  op.Reset(Sample(), {});
  const double h = 1e-6;
  for (const double t : {1.2, 1.4, 1.7, 2.9}) {
    core::Pose X;
    teleop::Vector6d V;
    op.EvaluateAt(t, &X, &V);
    const core::Pose a = op.PoseAt(t - h), b = op.PoseAt(t + h);
    teleop::Vector6d fd;
    fd.head<3>() = (b.p - a.p) / (2 * h);
    fd.tail<3>() = core::QuatLog(core::QuatMultiply(b.q, core::QuatConjugate(a.q))) / (2 * h);
    EXPECT_TRUE(CompareMatrices(V, fd, kFiniteDifference)) << "t = " << t;
  }
  // constant per segment: the first segment's twist is the difference quotient
  teleop::Vector6d V;
  op.EvaluateAt(1.01, nullptr, &V);
  EXPECT_TRUE(CompareMatrices(V.head<3>(), Eigen::Vector3d(0.2, -0.4, 0.0), kExact));
  EXPECT_TRUE(CompareMatrices(V.tail<3>(), Eigen::Vector3d(0.0, M_PI / 4 / 0.5, 0.0), kExact));
}

TEST(RecordedOperatorTest, HoldsBeforeAndAfterAndIsDoneAtTheEnd) {
  const Recording rec = Sample();
  RecordedOperator op;
  RecordedOptions o;
  o.start_s = 2.0;
  op.Reset(rec, o);
  EXPECT_DOUBLE_EQ(op.duration_s(), 4.0);
  const OperatorOutput before = StepAt(&op, 1.0);
  EXPECT_EQ(before.phase, 0);
  EXPECT_STREQ(op.PhaseName(before.phase), "hold");
  EXPECT_FALSE(before.done);
  EXPECT_TRUE(CompareMatrices(before.X_cmd.p, rec.pose[0].p, 0.0));
  EXPECT_TRUE(CompareMatrices(before.V_cmd, teleop::Vector6d::Zero(), 0.0));
  // trial time 2.5 plays recording time 1.5 (the second sample)
  const OperatorOutput during = StepAt(&op, 2.5);
  EXPECT_EQ(during.phase, 1);
  EXPECT_STREQ(op.PhaseName(1), "replay");
  EXPECT_TRUE(CompareMatrices(during.X_cmd.p, rec.pose[1].p, 0.0));
  const OperatorOutput after = StepAt(&op, 10.0);
  EXPECT_EQ(after.phase, 2);
  EXPECT_STREQ(op.PhaseName(2), "done");
  EXPECT_TRUE(after.done);
  EXPECT_TRUE(CompareMatrices(after.X_cmd.p, rec.pose[2].p, 0.0));
  EXPECT_TRUE(CompareMatrices(after.X_cmd.q, rec.pose[2].q, 0.0));
  EXPECT_TRUE(CompareMatrices(after.V_cmd, teleop::Vector6d::Zero(), 0.0));
  EXPECT_TRUE(StepAt(&op, 4.0).done);  // exactly at the end
  EXPECT_FALSE(StepAt(&op, 3.999).done);
}

// interpolation: hold gives each sample's pose bit for bit from its time until the next, twist 0
TEST(RecordedOperatorTest, HoldInterpolationIsSampleAndHoldWithZeroTwist) {
  const Recording rec = Sample();
  RecordedOperator op;
  RecordedOptions o;
  o.hold = true;
  op.Reset(rec, o);
  for (const auto& [t, i] :
       {std::pair{0.5, 0}, std::pair{1.0, 0}, std::pair{1.499, 0}, std::pair{1.5, 1},
        std::pair{2.9, 1}, std::pair{3.0, 2}, std::pair{9.0, 2}}) {
    const OperatorOutput out = StepAt(&op, t - 1.0);  // trial time t plays t_first + t
    SCOPED_TRACE(t);
    EXPECT_TRUE(CompareMatrices(out.X_cmd.p, op.recording().pose[i].p, 0.0));
    EXPECT_TRUE(CompareMatrices(out.X_cmd.q, op.recording().pose[i].q, 0.0));
    EXPECT_TRUE(CompareMatrices(out.V_cmd, teleop::Vector6d::Zero(), 0.0));
  }
  const core::ConfigNode node =
      core::ConfigNode::Parse("file: a.csv\ninterpolation: hold\n", "/t/trial.yaml");
  EXPECT_TRUE(ParseRecordedOptions(node).hold);
  EXPECT_FALSE(
      ParseRecordedOptions(core::ConfigNode::Parse("file: a.csv\n", "/t/trial.yaml")).hold);
}

TEST(RecordedOperatorTest, GripperAndModeAreSampleAndHold) {
  RecordedOperator op;
  op.Reset(Sample(), {});
  // the first tick requests the recording's initial mode, later ticks only changes
  OperatorOutput out = StepAt(&op, 0.0);
  EXPECT_FALSE(out.gripper_closed);
  EXPECT_EQ(out.mode_request, 0);
  // trial time t plays recording time 1 + t
  out = StepAt(&op, 0.49);
  EXPECT_FALSE(out.gripper_closed);
  EXPECT_EQ(out.mode_request, -1);
  out = StepAt(&op, 0.5);
  EXPECT_TRUE(out.gripper_closed);
  EXPECT_EQ(out.mode_request, -1);
  out = StepAt(&op, 1.99);
  EXPECT_EQ(out.mode_request, -1);
  out = StepAt(&op, 2.0);
  EXPECT_TRUE(out.gripper_closed);
  EXPECT_EQ(out.mode_request, 2);
  out = StepAt(&op, 5.0);
  EXPECT_TRUE(out.gripper_closed);
  EXPECT_EQ(out.mode_request, -1);
  // without the columns: open, no requests
  RecordedOperator bare;
  bare.Reset(ParseRecording("t,x,y,z,qw,qx,qy,qz\n0,0,0,0,1,0,0,0\n1,0,0,0,1,0,0,0\n", "b.csv"),
             {});
  EXPECT_FALSE(StepAt(&bare, 0.5).gripper_closed);
  EXPECT_EQ(StepAt(&bare, 0.5).mode_request, -1);
}

TEST(RecordedOperatorTest, TimeScaleStretchesTimeAndScalesTheTwist) {
  const Recording rec = Sample();
  RecordedOperator normal, slow;
  normal.Reset(rec, {});
  RecordedOptions o;
  o.time_scale = 0.5;
  slow.Reset(rec, o);
  EXPECT_DOUBLE_EQ(slow.duration_s(), 4.0);
  // trial time t plays recording time 1 + 0.5 t
  for (const double t : {0.1, 0.4, 1.3, 3.7}) {
    const OperatorOutput a = StepAt(&slow, t), b = StepAt(&normal, 0.5 * t);
    EXPECT_TRUE(CompareMatrices(a.X_cmd.p, b.X_cmd.p, kExact)) << t;
    EXPECT_TRUE(CompareMatrices(a.X_cmd.q, b.X_cmd.q, kExact)) << t;
    EXPECT_TRUE(CompareMatrices(a.V_cmd, 0.5 * b.V_cmd, kExact)) << t;
  }
}

TEST(RecordedOperatorTest, ScheduleFiresOnceAtItsTime) {
  RecordedOptions o;
  ModeSwitch s;
  s.time_s = 0.25;
  s.mode = static_cast<int>(teleop::Mode::kShared);
  o.schedule = {s};
  RecordedOperator op;
  op.Reset(ParseRecording("t,x,y,z,qw,qx,qy,qz\n0,0,0,0,1,0,0,0\n1,0,0,0,1,0,0,0\n", "b.csv"), o);
  EXPECT_EQ(StepAt(&op, 0.2).mode_request, -1);
  EXPECT_EQ(StepAt(&op, 0.25).mode_request, 1);
  EXPECT_EQ(StepAt(&op, 0.3).mode_request, -1);
}

TEST(RecordedOperatorTest, ResetRefusesBadInput) {
  RecordedOperator op;
  Recording rec = Sample();
  RecordedOptions o;
  o.time_scale = 0.0;
  EXPECT_THROW(op.Reset(rec, o), std::invalid_argument);
  o = {};
  ModeSwitch s;
  s.after_phase = "replay";
  o.schedule = {s};
  EXPECT_THROW(op.Reset(rec, o), std::invalid_argument);
  rec.t.resize(1);
  rec.pose.resize(1);
  EXPECT_THROW(op.Reset(rec, {}), std::invalid_argument);
  RecordedOperator never_reset;
  const delay::Received<teleop::DownlinkPacket> feedback;
  OperatorInput in;
  in.feedback = &feedback;
  OperatorOutput out;
  EXPECT_EQ(never_reset.Step(in, &out), core::Status::kNotReset);
}

TEST(RecordedOptionsTest, ParsesAndResolvesTheFileAgainstTheConfigFolder) {
  const core::ConfigNode root = core::ConfigNode::Parse(
      "recorded:\n  file: demos/demo_1.csv\n  start_s: 0.5\n  time_scale: 2\n"
      "  schedule: [{time_s: 3, mode: sc}]\n",
      "/trials/a/trial.yaml");
  const RecordedOptions o = ParseRecordedOptions(root.Child("recorded"));
  EXPECT_EQ(o.file, std::filesystem::path("/trials/a/demos/demo_1.csv"));
  EXPECT_EQ(o.start_s, 0.5);
  EXPECT_EQ(o.time_scale, 2.0);
  ASSERT_EQ(o.schedule.size(), 1u);
  EXPECT_EQ(o.schedule[0].time_s, 3.0);
  EXPECT_EQ(o.schedule[0].mode, static_cast<int>(teleop::Mode::kShared));
  // a mode beyond the paper's four, by name, when the modes offered have it (its index)
  const RecordedOptions blend = ParseRecordedOptions(
      core::ConfigNode::Parse("file: a.csv\nschedule: [{time_s: 1, mode: blend}]\n",
                              "/t/trial.yaml"),
      {"dc", "sc", "ac", "vfc", "blend"});
  ASSERT_EQ(blend.schedule.size(), 1u);
  EXPECT_EQ(blend.schedule[0].mode, 4);
  const core::ConfigNode absolute =
      core::ConfigNode::Parse("file: /data/d.csv\n", "/trials/a/trial.yaml");
  EXPECT_EQ(ParseRecordedOptions(absolute).file, std::filesystem::path("/data/d.csv"));
  EXPECT_FALSE(ParseRecordedOptions(absolute).derive_gripper);
  EXPECT_FALSE(ParseRecordedOptions(absolute).posture_from_path);
  const RecordedOptions derive = ParseRecordedOptions(core::ConfigNode::Parse(
      "file: d.csv\ngripper: derive\nframes: f.csv\ndemo: 4\n"
      "dwell: {speed_m_s: 0.03, time_s: 0.5, distance_m: 0.01}\nposture: path\n",
      "/trials/a/trial.yaml"));
  EXPECT_TRUE(derive.derive_gripper);
  EXPECT_EQ(derive.frames, std::filesystem::path("/trials/a/f.csv"));
  EXPECT_EQ(derive.demo, 4);
  EXPECT_EQ(derive.derivation.speed_m_s, 0.03);
  EXPECT_EQ(derive.derivation.dwell_s, 0.5);
  EXPECT_EQ(derive.derivation.distance_m, 0.01);
  EXPECT_TRUE(derive.posture_from_path);
}

TEST(RecordedOptionsTest, BadKeysAndValuesAreLocated) {
  const auto parse = [](const std::string& text) {
    return [text] { ParseRecordedOptions(core::ConfigNode::Parse(text, "trial.yaml")); };
  };
  EXPECT_EQ(ConfigErrorOf(parse("file: a.csv\ntime_scael: 2\n")),
            "trial.yaml:2:1: unknown key 'time_scael' (expected one of: file, start_s, "
            "time_scale, interpolation, schedule, gripper, frames, demo, dwell, posture)");
  EXPECT_EQ(ConfigErrorOf(parse("file: a.csv\ngripper: guess\n")),
            "trial.yaml:2:10: gripper: unknown gripper source 'guess' (expected one of: column, "
            "derive)");
  EXPECT_EQ(ConfigErrorOf(parse("file: a.csv\ndwell: {speed_m_s: 0.02, time_s: -1}\n")),
            "trial.yaml:2:34: dwell.time_s: must be >= 0");
  EXPECT_EQ(ConfigErrorOf(parse("file: a.csv\ndwell: {speed: 1}\n")),
            "trial.yaml:2:9: unknown key 'dwell.speed' (expected one of: speed_m_s, time_s, "
            "distance_m)");
  EXPECT_EQ(ConfigErrorOf(parse("file: a.csv\nposture: ik\n")),
            "trial.yaml:2:10: posture: unknown posture source 'ik' (expected one of: config, "
            "path)");
  EXPECT_EQ(ConfigErrorOf(parse("file: a.csv\ndemo: -2\n")),
            "trial.yaml:2:7: demo: must be a demonstration number >= 1 (0: from the name)");
  EXPECT_EQ(ConfigErrorOf(parse("file: a.csv\ninterpolation: cubic\n")),
            "trial.yaml:2:16: interpolation: unknown interpolation 'cubic' (expected one of: "
            "linear, hold)");
  EXPECT_EQ(ConfigErrorOf(parse("start_s: 1\n")), "trial.yaml:1:1: missing key 'file'");
  EXPECT_EQ(ConfigErrorOf(parse("file: a.csv\ntime_scale: 0\n")),
            "trial.yaml:2:13: time_scale: must be a playback rate > 0, got 0");
  EXPECT_EQ(ConfigErrorOf(parse("file: a.csv\nstart_s: -1\n")),
            "trial.yaml:2:10: start_s: must be a time >= 0 s, got -1");
  EXPECT_EQ(ConfigErrorOf(parse("file: a.csv\nschedule:\n  - {after: replay, mode: sc}\n")),
            "trial.yaml:3:6: unknown key 'schedule[0].after' (expected one of: time_s, mode)");
  EXPECT_EQ(ConfigErrorOf(parse("file: a.csv\nschedule:\n  - {time_s: 1, mode: xx}\n")),
            "trial.yaml:3:23: schedule[0].mode: unknown mode 'xx' (expected one of: dc, sc, ac, "
            "vfc; direct, shared, autonomous, virtual_fixture)");
  EXPECT_EQ(ConfigErrorOf(parse("file: a.csv\nschedule:\n  - {mode: sc}\n")),
            "trial.yaml:3:5: schedule[0]: a mode switch needs exactly one of 'time_s'");
}

TEST(RecordedOperatorTest, RealRecordingLoadsAndReplays) {
  for (int k = 1; k <= 8; ++k) {
    const Recording rec =
        ReadRecording(testing::ValveDataDir() / ("demo_" + std::to_string(k) + ".csv"));
    ASSERT_EQ(rec.t.size(), 200u) << k;
    EXPECT_TRUE(rec.gripper.empty());
    EXPECT_TRUE(rec.mode.empty());
    RecordedOperator op;
    op.Reset(rec, {});
    EXPECT_NEAR(op.duration_s(), rec.t.back() - rec.t.front(), 1e-12);
    // replay at 1 kHz: every sample hit exactly at its time, the path continuous, done at the end
    const double dt = 1e-3;
    core::Pose previous = rec.pose.front();
    double max_step = 0.0, max_turn = 0.0;
    std::size_t next = 0;
    for (long i = 0; i * dt <= op.duration_s() + 0.1; ++i) {
      const double t = i * dt;
      const OperatorOutput out = StepAt(&op, t);
      EXPECT_NEAR(out.X_cmd.q.norm(), 1.0, kExact);
      max_step = std::max(max_step, (out.X_cmd.p - previous.p).norm());
      max_turn = std::max(max_turn, QuatDistance(out.X_cmd.q, previous.q));
      previous = out.X_cmd;
      const double t_rec = rec.t.front() + t;
      while (next < rec.t.size() && rec.t[next] <= t_rec + 1e-9) {
        if (std::abs(rec.t[next] - t_rec) < 1e-9) {
          EXPECT_TRUE(CompareMatrices(out.X_cmd.p, rec.pose[next].p, 1e-9)) << k << " " << next;
        }
        ++next;
      }
      EXPECT_EQ(out.done, t >= op.duration_s()) << t;
    }
    // hand speeds of a person: well under 1 m/s and 2π rad/s at 1 ms steps
    EXPECT_LT(max_step, 1e-3) << k;
    EXPECT_LT(max_turn, 6.3e-3) << k;
  }
}

}  // namespace
}  // namespace teleassist::operators
