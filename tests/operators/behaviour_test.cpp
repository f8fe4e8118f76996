// The scripted operator's behaviours of issue 20 in the closed loop without a simulator
// (remote_loop.hpp): Fitts timing against the formula, acceptance on what the feedback shows,
// adaptation, the failed state's retry and give-up.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "remote_loop.hpp"
#include "teleassist/operators/fitts.hpp"
#include "teleassist/operators/scripted_operator.hpp"

namespace teleassist::operators {
namespace {

using teleop::TaskKind;
using testloop::LoopOptions;
using testloop::LoopResult;
using testloop::RunLoop;

constexpr double kDeg = M_PI / 180.0;
constexpr double kTick = 1e-3;  // the loop's tick: a stroke's start and end are found to one tick

ScriptedOptions Options(TaskKind task) {
  ScriptedOptions o;
  o.task = task;
  o.open_angle_rad = 0.0;
  return o;
}

ScriptedOptions Fitts(TaskKind task, Acceptance acceptance) {
  ScriptedOptions o = Options(task);
  o.timing = Timing::kFitts;
  o.acceptance = acceptance;
  o.reaction_s = 0.22;
  o.fitts.a_s = 0.4;
  o.fitts.b_s_per_bit = 1.0 / 2.88;
  return o;
}

LoopOptions Loop(TaskKind task, double delay_s = 0.0) {
  LoopOptions o;
  o.task = task;
  o.delay_s = delay_s;
  return o;
}

struct Outcome {
  LoopResult loop;
  int failed_attempts = 0, corrections = 0, unfollowed = 0;
  bool adapted = false, gave_up = false;
  double adapted_time = -1.0;
};

Outcome RunOperator(const ScriptedOptions& options, const LoopOptions& loop, std::uint64_t seed = 1) {
  ScriptedOperator op;
  op.Reset(options, testloop::StartPose(), seed);
  Outcome out;
  out.loop = RunLoop(&op, loop);
  out.failed_attempts = op.failed_attempts();
  out.corrections = op.corrections();
  out.unfollowed = op.unfollowed_strokes();
  out.adapted = op.adapted();
  out.adapted_time = op.adapted_time();
  out.gave_up = op.gave_up();
  return out;
}

// one stroke of the command stream: where the twist is non-zero, and the poses around it
struct Stroke {
  double start = 0.0, end = 0.0;
  core::Pose from, to;
  int phase = 0;  ///< the operator's phase when it began
};

std::vector<Stroke> Strokes(const std::vector<testloop::Tick>& stream) {
  std::vector<Stroke> out;
  bool moving = false;
  for (std::size_t k = 1; k < stream.size(); ++k) {
    const bool now = stream[k].out.V_cmd.norm() > 0.0;
    if (now && !moving) {
      out.push_back({stream[k - 1].t, 0.0, stream[k - 1].out.X_cmd, {}, stream[k].out.phase});
    }
    if (!now && moving) {
      out.back().end = stream[k].t;
      out.back().to = stream[k].out.X_cmd;
    }
    moving = now;
  }
  if (moving) out.pop_back();
  return out;
}

TEST(FittsTest, FormulaAndEffectiveWidth) {
  // Shannon form: D = W gives 1 bit, D = 3 W gives 2 bits
  EXPECT_DOUBLE_EQ(FittsIndexOfDifficulty(0.04, 0.04), 1.0);
  EXPECT_DOUBLE_EQ(FittsIndexOfDifficulty(0.12, 0.04), 2.0);
  EXPECT_DOUBLE_EQ(FittsIndexOfDifficulty(-1.0, 0.04), 0.0);
  EXPECT_DOUBLE_EQ(FittsMovementTime(0.4, 0.5, 0.28, 0.04), 0.4 + 0.5 * 3.0);
  // (F2): ±W_e/2 = ±2.0665 σ holds 96.1 % of a normal; (F3): the χ₃ distribution holds the same
  // within W/2 = 2.895 σ (P(χ₃ <= x) = erf(x/√2) − √(2/π) x e^(−x²/2))
  const double one_d = std::erf(0.5 * kEffectiveWidthPerStd / std::sqrt(2.0));
  const double x = 0.5 * kEffectiveWidthPerStd3d;
  const double three_d = std::erf(x / std::sqrt(2.0)) - std::sqrt(2.0 / M_PI) * x * std::exp(-0.5 * x * x);
  EXPECT_NEAR(one_d, 0.9612, 1e-4);
  EXPECT_NEAR(three_d, one_d, 2e-4);  // the constants are rounded to 4 digits
}

TEST(FittsTest, StrokeDurationsFollowTheFormula) {
  for (const TaskKind task : {TaskKind::kTarget, TaskKind::kValve}) {
    for (const double b : {0.25, 1.0 / 2.88, 0.6}) {
      ScriptedOptions o = Fitts(task, Acceptance::kView);
      o.fitts.b_s_per_bit = b;
      LoopOptions loop = Loop(task);
      loop.record_stream = true;
      const Outcome r = RunOperator(o, loop, 5);
      ASSERT_TRUE(r.loop.success);
      int checked = 0;
      for (const Stroke& s : Strokes(r.loop.stream)) {
        // the width of the via-point the stroke goes to (the valve's turn is an arc: below)
        const int phase = s.phase;
        double w_p = o.fitts.approach_width_m;
        if (task == TaskKind::kTarget && phase == 1) w_p = o.fitts.insert_width_m;
        if (task == TaskKind::kValve && phase == 1) w_p = o.fitts.grasp_width_m;
        if (task == TaskKind::kValve && phase != 0 && phase != 1 && phase != 5) continue;
        const double w_r =
            task == TaskKind::kTarget ? o.fitts.orientation_width_rad : o.fitts.grip_width_rad;
        const double distance = (s.to.p - s.from.p).norm();
        const double angle =
            core::QuatLog(core::QuatMultiply(s.to.q, core::QuatConjugate(s.from.q))).norm();
        const double expected = std::max(FittsMovementTime(o.fitts.a_s, b, distance, w_p),
                                         FittsMovementTime(o.fitts.a_s, b, angle, w_r));
        EXPECT_NEAR(s.end - s.start, expected, 2 * kTick)
            << TaskName(task) << " b " << b << " phase " << phase << " D " << distance
            << " angle " << angle;
        ++checked;
      }
      EXPECT_GE(checked, task == TaskKind::kTarget ? 2 : 3);
      if (task == TaskKind::kValve) {
        // the turn: D = |Δθ| against the turn width (90° to open)
        for (const Stroke& s : Strokes(r.loop.stream)) {
          if (s.phase != 3) continue;
          const double expected =
              FittsMovementTime(o.fitts.a_s, b, M_PI / 2, o.fitts.turn_width_rad);
          EXPECT_NEAR(s.end - s.start, expected, 2 * kTick) << "turn, b " << b;
          break;
        }
      }
      // the first stroke starts one reaction time after the first view (t = 0, no delay)
      EXPECT_NEAR(Strokes(r.loop.stream).front().start, o.reaction_s, 2 * kTick);
    }
  }
}

TEST(FittsTest, EndPointScatterFollowsTheWidth) {
  // the approach stroke's end (the command at rest) about the approach point, over seeds: per-axis
  // std W / 5.79 (fitts.hpp, Eq. F3)
  const ScriptedOptions o = Fitts(TaskKind::kTarget, Acceptance::kView);
  const core::Pose target = testloop::TargetPose();
  const Eigen::Vector3d approach =
      target.p - o.approach_distance_m * core::QuatToRotation(target.q).col(2);
  double sum2 = 0.0;
  int n = 0;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    LoopOptions loop = Loop(TaskKind::kTarget);
    loop.record_stream = true;
    loop.time_limit_s = 3.0;
    const Outcome r = RunOperator(o, loop, seed);
    const std::vector<Stroke> strokes = Strokes(r.loop.stream);
    ASSERT_FALSE(strokes.empty());
    sum2 += (strokes[0].to.p - approach).squaredNorm();
    n += 3;
  }
  const double sigma = std::sqrt(sum2 / n), expected = o.fitts.approach_width_m / 5.79;
  std::printf("[ scatter  ] approach end std %.2f mm per axis (W / 5.79 = %.2f mm)\n", 1e3 * sigma,
              1e3 * expected);
  // 600 squared normals: the std's relative standard error is 1/√(2·600) ≈ 3 %: 4 of them
  EXPECT_NEAR(sigma, expected, 0.12 * expected);
}

// An ideal assistance puts the hand where the task is (the operator's belief error undone).
LoopOptions Assisted(TaskKind task, const teleop::PerceptionError& e, double delay_s) {
  LoopOptions loop = Loop(task, delay_s);
  if (task == TaskKind::kValve) loop.assist_valve_rotation = -e.valve_angle_rad;
  if (task == TaskKind::kTarget) loop.assist_shift = -e.target_position;
  return loop;
}

TEST(AcceptanceTest, AcceptsWhatItSeesAndDoesNotFightTheAssistance) {
  for (const TaskKind task : {TaskKind::kValve, TaskKind::kTarget}) {
    ScriptedOptions o = Options(task);
    o.perception.valve_angle_rad = 30.0 * kDeg;
    o.perception.target_position = Eigen::Vector3d(0.05, 0.0, 0.0);
    const LoopOptions loop = Assisted(task, o.perception, 0.5);
    // what it sees: the hand at the handle (target) in the view, the grasp: no correction
    o.acceptance = Acceptance::kView;
    const Outcome view = RunOperator(o, loop);
    EXPECT_TRUE(view.loop.success) << TaskName(task);
    EXPECT_EQ(view.corrections, 0) << TaskName(task);
    EXPECT_EQ(view.failed_attempts, 0) << TaskName(task);
    // its belief: the hand looks off its believed via-point, so it corrects against the
    // assistance, which undoes each correction's belief part again
    o.acceptance = Acceptance::kInsist;
    const Outcome insist = RunOperator(o, loop);
    EXPECT_GT(insist.corrections, 0) << TaskName(task);
    if (insist.loop.success) {
      EXPECT_GT(insist.loop.completion_time, view.loop.completion_time) << TaskName(task);
    }
    std::printf("[ accept   ] %s: view %s %.2f s, 0 corrections; insist %s %.2f s, %d corrections\n",
                std::string(TaskName(task)).c_str(), view.loop.success ? "done" : "failed",
                view.loop.completion_time, insist.loop.success ? "done" : "failed",
                insist.loop.completion_time, insist.corrections);
  }
}

TEST(AcceptanceTest, WithoutAssistanceItCorrectsByWhatItSees) {
  // direct control with a 30° belief error: the first reach lands where it believes the handle is;
  // the view shows the miss before the grasp, it corrects by the error it sees and grasps at once
  // (the insisting operator closes the gripper there and needs failed attempts to learn)
  ScriptedOptions o = Options(TaskKind::kValve);
  o.perception.valve_angle_rad = 30.0 * kDeg;
  o.acceptance = Acceptance::kView;
  const Outcome view = RunOperator(o, Loop(TaskKind::kValve, 0.5));
  EXPECT_TRUE(view.loop.success);
  EXPECT_EQ(view.failed_attempts, 0);
  EXPECT_GE(view.corrections, 1);
  ASSERT_EQ(view.loop.grasp_attempt_distance.size(), 1u);
  EXPECT_LT(view.loop.grasp_attempt_distance[0], 0.02);
  o.acceptance = Acceptance::kInsist;
  const Outcome insist = RunOperator(o, Loop(TaskKind::kValve, 0.5));
  EXPECT_TRUE(insist.loop.success);
  EXPECT_EQ(insist.failed_attempts, 3);  // 9.06, 4.57, 2.29 cm misses (scripted_operator_test)
  EXPECT_LT(view.loop.completion_time, insist.loop.completion_time);
}

TEST(AcceptanceTest, TargetAcceptedOnTheSuccessTheFeedbackShows) {
  // on the target as it sees it yet no success shown: it corrects by what it sees; the success
  // the feedback shows ends its script, whatever its belief says
  ScriptedOptions o = Fitts(TaskKind::kTarget, Acceptance::kView);
  o.perception.target_position = Eigen::Vector3d(0.0, 0.04, 0.0);
  const Outcome r = RunOperator(o, Loop(TaskKind::kTarget, 1.0), 3);
  EXPECT_TRUE(r.loop.success);
  EXPECT_TRUE(r.loop.done);
  EXPECT_EQ(r.failed_attempts, 0);
  EXPECT_GE(r.corrections, 1);
  EXPECT_LT(r.loop.tip_error, 0.01);
  EXPECT_GE(r.loop.done_time, r.loop.completion_time + 1.0);  // it saw the success one delay later
}

TEST(AdaptationTest, StopsCorrectingWhenTheRemoteDoesNotFollow) {
  for (const int n : {1, 2, 3}) {
    ScriptedOptions o = Fitts(TaskKind::kTarget, Acceptance::kView);
    o.adaptation.unfollowed_strokes = n;
    o.failed_state.enabled = true;
    o.failed_state.retries = 0;
    LoopOptions loop = Loop(TaskKind::kTarget, 0.5);
    loop.frozen_remote = true;
    const Outcome r = RunOperator(o, loop);
    EXPECT_TRUE(r.adapted || r.failed_attempts > 0) << n;
    EXPECT_GE(r.adapted_time, 0.0) << n;
    EXPECT_EQ(r.unfollowed, n) << n;
    // the approach stroke is the first unfollowed one (a waypoint: no correction there), the
    // insert the second, each correction at the insert the next; adapted, it makes none, and the
    // insert fails: max(0, n − 2) corrections
    EXPECT_EQ(r.corrections, std::max(0, n - 2)) << n;
    EXPECT_TRUE(r.gave_up) << n;
    EXPECT_FALSE(r.loop.success);
  }
  // never adapting (0): it corrects max_corrections times at the insert
  ScriptedOptions o = Fitts(TaskKind::kTarget, Acceptance::kView);
  o.failed_state.enabled = true;
  o.failed_state.retries = 0;
  LoopOptions loop = Loop(TaskKind::kTarget, 0.5);
  loop.frozen_remote = true;
  const Outcome never = RunOperator(o, loop);
  EXPECT_FALSE(never.adapted);
  EXPECT_EQ(never.corrections, o.max_corrections);
}

TEST(FailedStateTest, RetriesThenGivesUpAndStopsActing) {
  // a 30° belief error that halves after each failed grasp needs 3 failed attempts (9.06, 4.57 and
  // 2.29 cm misses, then 1.15 cm holds): with 3 retries it succeeds, with 2 it gives up
  ScriptedOptions o = Options(TaskKind::kValve);
  o.perception.valve_angle_rad = 30.0 * kDeg;
  o.failed_state.enabled = true;
  o.failed_state.retries = 3;
  LoopOptions loop = Loop(TaskKind::kValve, 0.5);
  loop.record_stream = true;
  const Outcome enough = RunOperator(o, loop);
  EXPECT_TRUE(enough.loop.success);
  EXPECT_TRUE(enough.loop.done);
  EXPECT_FALSE(enough.loop.gave_up);
  EXPECT_EQ(enough.failed_attempts, 3);
  o.failed_state.retries = 2;
  loop.stop_when_done = false;  // run to the time limit: nothing moves after the give-up
  loop.time_limit_s = 60.0;
  const Outcome short_of = RunOperator(o, loop);
  EXPECT_FALSE(short_of.loop.success);
  EXPECT_FALSE(short_of.loop.done);
  EXPECT_TRUE(short_of.loop.gave_up);
  EXPECT_EQ(short_of.failed_attempts, 3);
  ASSERT_EQ(short_of.loop.grasp_attempt_distance.size(), 3u);
  const core::Pose& last = short_of.loop.stream.back().out.X_cmd;
  for (const testloop::Tick& k : short_of.loop.stream) {
    if (k.t < short_of.loop.gave_up_time) continue;
    EXPECT_TRUE(k.out.gave_up);
    EXPECT_FALSE(k.out.gripper_closed) << k.t;
    EXPECT_EQ(k.out.V_cmd.norm(), 0.0) << k.t;
    EXPECT_LT((k.out.X_cmd.p - last.p).norm(), 1e-12) << k.t;
  }
  // the same without a failed state: it keeps trying to the time limit (today's operator)
  o.failed_state.enabled = false;
  const Outcome legacy = RunOperator(o, loop);
  EXPECT_TRUE(legacy.loop.success);
  EXPECT_FALSE(legacy.loop.gave_up);
}

TEST(FailedStateTest, ScriptEndingWithoutSuccessInViewIsAFailedAttempt) {
  // the valve does not turn: grasp, turn, release and retreat, and the feedback shows no success;
  // today's operator reports done, one with a failed state retries and then gives up
  ScriptedOptions o = Fitts(TaskKind::kValve, Acceptance::kView);
  o.max_corrections = 1;
  LoopOptions loop = Loop(TaskKind::kValve, 0.5);
  loop.valve_locked = true;
  const Outcome legacy = RunOperator(o, loop);
  EXPECT_TRUE(legacy.loop.done);
  EXPECT_FALSE(legacy.loop.success);
  EXPECT_FALSE(legacy.loop.gave_up);
  o.failed_state.enabled = true;
  o.failed_state.retries = 1;
  const Outcome failed = RunOperator(o, loop);
  EXPECT_FALSE(failed.loop.done);
  EXPECT_TRUE(failed.loop.gave_up);
  EXPECT_EQ(failed.failed_attempts, 2);
  EXPECT_EQ(failed.loop.grasp_attempt_distance.size(), 2u);  // it tried twice
  EXPECT_GT(failed.loop.gave_up_time, legacy.loop.done_time);
}

}  // namespace
}  // namespace teleassist::operators
