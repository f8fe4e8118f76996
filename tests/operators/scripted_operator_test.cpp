// The scripted operator in a small closed loop without a simulator (remote_loop.hpp): a remote
// that follows the received command, fixed-delay links, the workcell's valve and target in plain
// geometry.

#include "teleassist/operators/scripted_operator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>

#include "remote_loop.hpp"
#include "teleassist/core/config.hpp"
#include "teleassist/core/error.hpp"
#include "testing.hpp"

namespace teleassist::operators {
namespace {

using teleop::TaskKind;
using testloop::LoopOptions;
using testloop::LoopResult;
using testloop::RunLoop;

constexpr double kDeg = M_PI / 180.0;
// the links send on a 10 ms grid, so each of the operator's waits may end up to one packet later
constexpr double kPacketPeriod = 0.01;

ScriptedOptions Defaults(TaskKind task) {
  ScriptedOptions o;
  o.task = task;
  o.open_angle_rad = 0.0;
  return o;
}

struct Outcome {
  LoopResult loop;
  int failed_attempts = 0;
  int corrections = 0;
};

Outcome RunScripted(const ScriptedOptions& options, const LoopOptions& loop,
                    std::uint64_t seed = 1) {
  ScriptedOperator op;
  op.Reset(options, testloop::StartPose(), seed);
  Outcome out;
  out.loop = RunLoop(&op, loop);
  out.failed_attempts = op.failed_attempts();
  out.corrections = op.corrections();
  return out;
}

LoopOptions Loop(TaskKind task, double delay_s = 0.0) {
  LoopOptions o;
  o.task = task;
  o.delay_s = delay_s;
  return o;
}

TEST(ScriptedOperatorTest, PhasesAreNamedPerTask) {
  ScriptedOperator op;
  op.Reset(Defaults(TaskKind::kValve), testloop::StartPose(), 1);
  ASSERT_EQ(op.NumPhases(), 7);
  const char* valve[] = {"approach", "reach", "grasp", "turn", "release", "retreat", "done"};
  for (int i = 0; i < 7; ++i) EXPECT_STREQ(op.PhaseName(i), valve[i]);
  op.Reset(Defaults(TaskKind::kTarget), testloop::StartPose(), 1);
  ASSERT_EQ(op.NumPhases(), 3);
  EXPECT_STREQ(op.PhaseName(1), "insert");
  EXPECT_STREQ(op.PhaseName(2), "done");
  EXPECT_EQ(ScriptedPhaseNames(TaskKind::kTarget),
            (std::vector<std::string>{"approach", "insert", "done"}));
}

TEST(ScriptedOperatorTest, CompletesBothTasksWithoutDelayOrPerceptionError) {
  const Outcome target = RunScripted(Defaults(TaskKind::kTarget), Loop(TaskKind::kTarget));
  EXPECT_TRUE(target.loop.success);
  EXPECT_TRUE(target.loop.done);
  EXPECT_EQ(target.loop.final_phase, 2);
  EXPECT_LT(target.loop.tip_error, 0.01);
  EXPECT_EQ(target.failed_attempts, 0);
  EXPECT_EQ(target.corrections, 0);
  // human-like at zero delay (simulated seconds; the paper's person took 7.2 s under delay)
  EXPECT_GT(target.loop.completion_time, 5.0);
  EXPECT_LT(target.loop.completion_time, 8.0);

  const Outcome valve = RunScripted(Defaults(TaskKind::kValve), Loop(TaskKind::kValve));
  EXPECT_TRUE(valve.loop.success);
  EXPECT_TRUE(valve.loop.done);
  EXPECT_EQ(valve.loop.final_phase, 6);
  // turned to the open angle (0) within the success tolerance, in fact exactly onto it
  EXPECT_NEAR(valve.loop.valve_angle, 0.0, 1e-6);
  EXPECT_EQ(valve.failed_attempts, 0);
  EXPECT_EQ(valve.corrections, 0);
  ASSERT_EQ(valve.loop.grasp_attempt_distance.size(), 1u);
  EXPECT_LT(valve.loop.grasp_attempt_distance[0], 1e-9);
  // the paper's person took 18.2 s under delay
  EXPECT_GT(valve.loop.completion_time, 10.0);
  EXPECT_LT(valve.loop.completion_time, 15.0);
}

TEST(ScriptedOperatorTest, CompletesBehindALaggingRemote) {
  LoopOptions loop = Loop(TaskKind::kValve);
  loop.lag_tau_s = 0.1;  // the remote arm follows with a 0.1 s first-order lag
  const Outcome valve = RunScripted(Defaults(TaskKind::kValve), loop);
  EXPECT_TRUE(valve.loop.success);
  EXPECT_TRUE(valve.loop.done);
  EXPECT_EQ(valve.failed_attempts, 0);
  loop.task = TaskKind::kTarget;
  const Outcome target = RunScripted(Defaults(TaskKind::kTarget), loop);
  EXPECT_TRUE(target.loop.success);
  EXPECT_LT(target.loop.tip_error, 0.01);
}

TEST(ScriptedOperatorTest, CompletionTimeGrowsWithDelayByTheWaitsOfMoveAndWait) {
  // every wait for feedback costs one round trip 2d, the first view and the last command one d:
  // target — first view, approach wait, insert arrives: 4d; valve — first view, approach, reach
  // and grasp waits, the turn arrives: 8d
  const double delays[] = {0.0, 0.5, 1.0, 2.0};
  for (const TaskKind task : {TaskKind::kTarget, TaskKind::kValve}) {
    const double per_delay = task == TaskKind::kTarget ? 4.0 : 8.0;
    double t0 = 0.0, previous = -1.0;
    for (const double d : delays) {
      const Outcome r = RunScripted(Defaults(task), Loop(task, d));
      ASSERT_TRUE(r.loop.success) << "delay " << d;
      const double t = r.loop.completion_time;
      std::printf("[ times    ] %s delay %.1f s: completion %.3f s, done %.3f s\n",
                  task == TaskKind::kTarget ? "target" : "valve", d, t, r.loop.done_time);
      if (d == 0.0) t0 = t;
      EXPECT_GT(t, previous) << "delay " << d;
      EXPECT_NEAR(t, t0 + per_delay * d, 5 * kPacketPeriod) << "delay " << d;
      previous = t;
    }
  }
}

// chord between the true and the perceived handle for an angle error e: 2 r sin(e / 2)
double Chord(double e) { return 2.0 * testloop::kHandleRadius * std::sin(std::abs(e) / 2.0); }

TEST(ScriptedOperatorTest, WrongValveBeliefMissesThenCorrectsFromTheDelayedView) {
  const double e0 = 30.0 * kDeg;
  ScriptedOptions o = Defaults(TaskKind::kValve);
  o.perception.valve_angle_rad = e0;
  // expected attempts: the error after k re-estimates is e0 f^k; the grasp holds once the chord
  // is within the grasp tolerance
  const LoopOptions base = Loop(TaskKind::kValve);
  int k = 0;
  while (Chord(e0 * std::pow(o.relearn_factor, k)) > base.grasp_tolerance_m) ++k;
  ASSERT_EQ(k, 3);  // 9.06, 4.57, 2.29 cm miss; 1.15 cm holds (tolerance 2 cm, factor 1/2)
  for (const double d : {0.0, 1.0}) {
    const Outcome r = RunScripted(o, Loop(TaskKind::kValve, d));
    ASSERT_EQ(r.loop.grasp_attempt_distance.size(), static_cast<std::size_t>(k + 1)) << d;
    // the first reach lands on the handle where the operator believes it: 2 r sin(15°) = 9.06 cm
    EXPECT_NEAR(r.loop.grasp_attempt_distance[0], 2 * 0.175 * std::sin(15 * kDeg), 1e-6);
    for (int i = 0; i <= k; ++i) {
      EXPECT_NEAR(r.loop.grasp_attempt_distance[i], Chord(e0 * std::pow(0.5, i)), 1e-6) << i;
    }
    EXPECT_EQ(r.failed_attempts, k);
    EXPECT_TRUE(r.loop.success) << d;
    EXPECT_TRUE(r.loop.done) << d;
    // it turns by what it believes: the residual belief error e0 f^k is the overshoot
    EXPECT_NEAR(r.loop.valve_angle, -e0 * std::pow(0.5, k), 1e-6);
    std::printf("[ times    ] valve, 30 deg belief error, delay %.1f s: completion %.3f s\n", d,
                r.loop.completion_time);
  }
  // a person who never looks again (relearn_factor 1) keeps missing until the time limit
  o.relearn_factor = 1.0;
  LoopOptions limited = base;
  limited.time_limit_s = 40.0;
  const Outcome stuck = RunScripted(o, limited);
  EXPECT_FALSE(stuck.loop.success);
  EXPECT_FALSE(stuck.loop.done);
  EXPECT_GE(stuck.failed_attempts, 3);
  for (const double distance : stuck.loop.grasp_attempt_distance) {
    EXPECT_NEAR(distance, Chord(e0), 1e-6);
  }
}

TEST(ScriptedOperatorTest, WrongTargetBeliefIsCorrectedAfterAFailedInsert) {
  ScriptedOptions o = Defaults(TaskKind::kTarget);
  o.perception.target_position = Eigen::Vector3d(0.03, 0.0, 0.0);  // 3 cm off
  const Outcome r = RunScripted(o, Loop(TaskKind::kTarget, 0.5));
  // 3 cm → 1.5 cm (still beyond the 1 cm success tolerance) → 0.75 cm: two failed inserts
  EXPECT_EQ(r.failed_attempts, 2);
  EXPECT_TRUE(r.loop.success);
  EXPECT_NEAR(r.loop.tip_error, 0.0075, 1e-6);
}

ScriptedOptions Imprecise(TaskKind task) {
  ScriptedOptions o = Defaults(task);
  o.imprecision.endpoint_scatter_m = 0.003;
  o.imprecision.endpoint_scatter_rad = 0.02;
  o.imprecision.tremor_rms_m = 0.001;
  o.imprecision.speed_variation = 0.15;
  return o;
}

TEST(ScriptedOperatorTest, SameSeedSameStreamOtherSeedOtherStream) {
  LoopOptions loop = Loop(TaskKind::kValve, 0.5);
  loop.record_stream = true;
  const ScriptedOptions o = Imprecise(TaskKind::kValve);
  const Outcome a = RunScripted(o, loop, 7), b = RunScripted(o, loop, 7),
                c = RunScripted(o, loop, 8);
  ASSERT_EQ(a.loop.stream.size(), b.loop.stream.size());
  for (std::size_t i = 0; i < a.loop.stream.size(); ++i) {
    const OperatorOutput &x = a.loop.stream[i].out, &y = b.loop.stream[i].out;
    ASSERT_TRUE((x.X_cmd.p.array() == y.X_cmd.p.array()).all() &&
                (x.X_cmd.q.array() == y.X_cmd.q.array()).all() &&
                (x.V_cmd.array() == y.V_cmd.array()).all() &&
                x.gripper_closed == y.gripper_closed && x.phase == y.phase)
        << "tick " << i;
  }
  EXPECT_TRUE(a.loop.success);
  EXPECT_TRUE(c.loop.success);
  double max_difference = 0.0;
  for (std::size_t i = 0; i < std::min(a.loop.stream.size(), c.loop.stream.size()); ++i) {
    max_difference = std::max(max_difference,
                              (a.loop.stream[i].out.X_cmd.p - c.loop.stream[i].out.X_cmd.p).norm());
  }
  EXPECT_GT(max_difference, 1e-3);
}

TEST(ScriptedOperatorTest, TremorHasTheConfiguredRmsInItsBand) {
  // without feedback the operator holds the start pose: the command is the start plus tremor
  ScriptedOptions o = Defaults(TaskKind::kValve);
  o.imprecision.tremor_rms_m = 0.0015;
  o.imprecision.tremor_frequency_hz = 9.0;
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    ScriptedOperator op;
    op.Reset(o, testloop::StartPose(), seed);
    const delay::Received<teleop::DownlinkPacket> nothing;
    double sum_x = 0.0, sum_v = 0.0;
    const int n = 20000;  // 20 s at 1 kHz: many beats of the ±15 % band
    for (int k = 0; k < n; ++k) {
      OperatorInput in;
      in.time = k * 1e-3;
      in.feedback = &nothing;
      OperatorOutput out;
      ASSERT_EQ(op.Step(in, &out), core::Status::kOk);
      sum_x += (out.X_cmd.p - testloop::StartPose().p).squaredNorm();
      sum_v += out.V_cmd.head<3>().squaredNorm();
    }
    const double rms = std::sqrt(sum_x / n), rms_v = std::sqrt(sum_v / n);
    std::printf("[ tremor   ] seed %d: RMS %.4f mm (configured 1.5), v/x %.1f rad/s\n",
                static_cast<int>(seed), 1e3 * rms, rms_v / rms);
    EXPECT_NEAR(rms, 0.0015, 0.2 * 0.0015) << seed;
    // band-limited: velocity RMS / displacement RMS = 2π f_rms, f_rms = 9 Hz · √mean(0.85²,
    // 1, 1.15²)
    const double f_rms = 9.0 * std::sqrt((0.85 * 0.85 + 1.0 + 1.15 * 1.15) / 3.0);
    EXPECT_NEAR(rms_v / rms, 2 * M_PI * f_rms, 0.1 * 2 * M_PI * f_rms) << seed;
  }
}

TEST(ScriptedOperatorTest, EndPointScatterHasTheConfiguredSpread) {
  // the approach stroke's end (the command when the insert begins) is the goal plus scatter
  ScriptedOptions o = Defaults(TaskKind::kTarget);
  o.imprecision.endpoint_scatter_m = 0.004;
  o.imprecision.endpoint_scatter_rad = 0.03;
  o.tolerance_m = 1.0;  // no corrections: every sample is one stroke's scatter
  o.tolerance_rad = 1.0;
  LoopOptions loop = Loop(TaskKind::kTarget);
  loop.record_stream = true;
  loop.time_limit_s = 6.5;
  const Eigen::Vector3d goal = testloop::TargetPose().p + Eigen::Vector3d(0, 0, 0.08);
  const core::Quat4 goal_q = testloop::StartPose().q;  // z already along the target's z
  const int runs = 40;
  Eigen::Vector3d sum_p = Eigen::Vector3d::Zero();
  double sq_p = 0.0, sq_r = 0.0;
  for (int s = 0; s < runs; ++s) {
    const Outcome r = RunScripted(o, loop, 100 + s);
    const testloop::Tick* insert = nullptr;
    for (const testloop::Tick& tick : r.loop.stream) {
      if (tick.out.phase == 1) {
        insert = &tick;
        break;
      }
    }
    ASSERT_NE(insert, nullptr) << "seed " << 100 + s;
    const Eigen::Vector3d e = insert->out.X_cmd.p - goal;
    sum_p += e;
    sq_p += e.squaredNorm();
    sq_r += core::QuatLog(core::QuatMultiply(insert->out.X_cmd.q, core::QuatConjugate(goal_q)))
                .squaredNorm();
  }
  // 3 axes × 40 strokes: the std estimate has relative std 1/√(2·120) ≈ 6.5 %; allow 3 of them
  const double n = 3.0 * runs;
  const double bound = 3.0 / std::sqrt(2.0 * n);
  std::printf("[ scatter  ] position std %.3f mm (4), rotation std %.4f rad (0.03)\n",
              1e3 * std::sqrt(sq_p / n), std::sqrt(sq_r / n));
  EXPECT_NEAR(std::sqrt(sq_p / n), 0.004, bound * 0.004);
  EXPECT_NEAR(std::sqrt(sq_r / n), 0.03, bound * 0.03);
  // unbiased: each axis's mean within 3 standard errors
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(sum_p(i) / runs, 0.0, 3 * 0.004 / std::sqrt(runs)) << i;
}

TEST(ScriptedOperatorTest, ModeScheduleFiresAtTheTimeAndAfterAPhase) {
  ScriptedOptions o = Defaults(TaskKind::kValve);
  ModeSwitch at_time, after_approach;
  at_time.time_s = 1.0;
  at_time.mode = static_cast<int>(teleop::Mode::kShared);
  after_approach.after_phase = "approach";
  after_approach.mode = static_cast<int>(teleop::Mode::kAutonomous);
  o.schedule = {at_time, after_approach};
  const LoopOptions loop = Loop(TaskKind::kValve, 0.5);
  ScriptedOperator op;
  op.Reset(o, testloop::StartPose(), 1);
  const LoopResult r = RunLoop(&op, loop);
  ASSERT_EQ(r.mode_requests.size(), 2u);
  EXPECT_NEAR(r.mode_requests[0].t, 1.0, 1e-12);
  EXPECT_EQ(r.mode_requests[0].out.mode_request, 1);
  // on the tick the operator leaves the approach
  double reach_begins = -1.0;
  for (const auto& [t, phase] : r.phase_changes) {
    if (phase == 1 && reach_begins < 0) reach_begins = t;
  }
  EXPECT_EQ(r.mode_requests[1].t, reach_begins);
  EXPECT_EQ(r.mode_requests[1].out.mode_request, 2);
  EXPECT_EQ(r.mode_requests[1].out.phase, 1);
}

TEST(ScriptedOperatorTest, ResetRefusesBadOptions) {
  ScriptedOperator op;
  ScriptedOptions o = Defaults(TaskKind::kValve);
  o.speed_m_s = 0.0;
  EXPECT_THROW(op.Reset(o, testloop::StartPose(), 1), std::invalid_argument);
  o = Defaults(TaskKind::kTarget);
  ModeSwitch s;
  s.after_phase = "grasp";  // not a phase of the target task
  o.schedule = {s};
  EXPECT_THROW(op.Reset(o, testloop::StartPose(), 1), std::invalid_argument);
  ScriptedOperator never_reset;
  const delay::Received<teleop::DownlinkPacket> nothing;
  OperatorInput in;
  in.feedback = &nothing;
  OperatorOutput out;
  EXPECT_EQ(never_reset.Step(in, &out), core::Status::kNotReset);
}

std::string ConfigErrorOf(const std::string& text, TaskKind task = TaskKind::kValve) {
  try {
    ParseScriptedOptions(core::ConfigNode::Parse(text, "trial.yaml"), task);
  } catch (const core::ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a ConfigError for:\n" << text;
  return "";
}

TEST(ScriptedOptionsTest, ParsesEverySetting) {
  const core::ConfigNode node = core::ConfigNode::Parse(
      "perception: {valve_angle_deg: 30, target_position: [0.01, 0, -0.02], "
      "target_rotation_deg: [0, 0, 10]}\n"
      "speed_m_s: 0.2\nangular_speed_rad_s: 1.0\nmin_move_s: 0.5\nturn_speed_rad_s: 0.4\n"
      "approach_distance_m: 0.1\ntolerance_m: 0.005\ntolerance_rad: 0.04\nreaction_s: 0.2\n"
      "settle_s: 0.25\nmax_corrections: 2\ngrasp_timeout_s: 0.8\nrelearn_factor: 0.3\n"
      "imprecision: {endpoint_scatter_m: 0.002, endpoint_scatter_rad: 0.01, tremor_rms_m: 0.0005, "
      "tremor_frequency_hz: 10, speed_variation: 0.1}\n"
      "schedule: [{time_s: 2.0, mode: sc}, {after: approach, mode: ac}]\n",
      "trial.yaml");
  const ScriptedOptions o = ParseScriptedOptions(node, TaskKind::kValve);
  EXPECT_EQ(o.task, TaskKind::kValve);
  EXPECT_NEAR(o.perception.valve_angle_rad, 30 * kDeg, 1e-15);
  EXPECT_TRUE(
      testing::CompareMatrices(o.perception.target_position, Eigen::Vector3d(0.01, 0, -0.02), 0));
  EXPECT_NEAR(o.perception.target_rotation.z(), 10 * kDeg, 1e-15);
  EXPECT_EQ(o.speed_m_s, 0.2);
  EXPECT_EQ(o.angular_speed_rad_s, 1.0);
  EXPECT_EQ(o.min_move_s, 0.5);
  EXPECT_EQ(o.turn_speed_rad_s, 0.4);
  EXPECT_EQ(o.approach_distance_m, 0.1);
  EXPECT_EQ(o.tolerance_m, 0.005);
  EXPECT_EQ(o.tolerance_rad, 0.04);
  EXPECT_EQ(o.reaction_s, 0.2);
  EXPECT_EQ(o.settle_s, 0.25);
  EXPECT_EQ(o.max_corrections, 2);
  EXPECT_EQ(o.grasp_timeout_s, 0.8);
  EXPECT_EQ(o.relearn_factor, 0.3);
  EXPECT_EQ(o.imprecision.endpoint_scatter_m, 0.002);
  EXPECT_EQ(o.imprecision.endpoint_scatter_rad, 0.01);
  EXPECT_EQ(o.imprecision.tremor_rms_m, 0.0005);
  EXPECT_EQ(o.imprecision.tremor_frequency_hz, 10.0);
  EXPECT_EQ(o.imprecision.speed_variation, 0.1);
  ASSERT_EQ(o.schedule.size(), 2u);
  EXPECT_EQ(o.schedule[0].time_s, 2.0);
  EXPECT_EQ(o.schedule[1].after_phase, "approach");
  EXPECT_EQ(o.schedule[1].mode, static_cast<int>(teleop::Mode::kAutonomous));
  // any mode the remote side offers, by name: its index in the list
  const ScriptedOptions blend = ParseScriptedOptions(
      core::ConfigNode::Parse("schedule: [{after: approach, mode: blend}]\n", "trial.yaml"),
      TaskKind::kValve, {"dc", "sc", "ac", "vfc", "blend"});
  ASSERT_EQ(blend.schedule.size(), 1u);
  EXPECT_EQ(blend.schedule[0].mode, 4);
  EXPECT_EQ(ConfigErrorOf("schedule: [{time_s: 1, mode: blend}]\n"),
            "trial.yaml:1:30: schedule[0].mode: unknown mode 'blend' (expected one of: dc, sc, "
            "ac, vfc; direct, shared, autonomous, virtual_fixture)");
  // an empty section: every default
  const ScriptedOptions d =
      ParseScriptedOptions(core::ConfigNode::Parse("{}", "t.yaml"), TaskKind::kTarget);
  EXPECT_EQ(d.task, TaskKind::kTarget);
  EXPECT_EQ(d.speed_m_s, ScriptedOptions{}.speed_m_s);
}

TEST(ScriptedOptionsTest, BadKeysAndValuesAreLocated) {
  EXPECT_EQ(
      ConfigErrorOf("speed_m_s: 0.1\nsetle_s: 0.2\n"),
      "trial.yaml:2:1: unknown key 'setle_s' (expected one of: perception, acceptance, timing, "
      "speed_m_s, angular_speed_rad_s, min_move_s, turn_speed_rad_s, fitts, approach_distance_m, "
      "tolerance_m, tolerance_rad, reaction_s, settle_s, rest_speed_m_s, rest_rate_rad_s, "
      "patience_s, max_corrections, grasp_timeout_s, relearn_factor, adaptation, failed_state, "
      "imprecision, schedule)");
  EXPECT_EQ(ConfigErrorOf("perception:\n  valve_angle: 30\n"),
            "trial.yaml:2:3: unknown key 'perception.valve_angle' (expected one of: "
            "valve_angle_deg, target_position, target_rotation_deg)");
  EXPECT_EQ(ConfigErrorOf("speed_m_s: -0.1\n"),
            "trial.yaml:1:12: speed_m_s: must be a speed > 0 m/s, got -0.1");
  EXPECT_EQ(ConfigErrorOf("relearn_factor: 1.5\n"),
            "trial.yaml:1:17: relearn_factor: must be in [0, 1], got 1.5");
  EXPECT_EQ(ConfigErrorOf("max_corrections: 1.5\n"),
            "trial.yaml:1:18: max_corrections: expected an integer, got '1.5'");
  EXPECT_EQ(ConfigErrorOf("imprecision:\n  tremor_rms_m: -1\n"),
            "trial.yaml:2:17: imprecision.tremor_rms_m: must be an RMS >= 0 m, got -1");
  EXPECT_EQ(ConfigErrorOf("perception: {target_position: [1, 2]}\n"),
            "trial.yaml:1:31: perception.target_position: expected 3 numbers, got 2");
  EXPECT_EQ(ConfigErrorOf("schedule: [{after: grasp, mode: sc}]\n", TaskKind::kTarget),
            "trial.yaml:1:20: schedule[0].after: unknown phase 'grasp' (expected one of: "
            "approach, insert, done)");
  EXPECT_EQ(ConfigErrorOf("schedule: [{time_s: -1, mode: sc}]\n"),
            "trial.yaml:1:21: schedule[0].time_s: must be a time >= 0 s, got -1");
}

}  // namespace
}  // namespace teleassist::operators
