#include "teleassist/operators/scripted_operator.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "teleassist/core/config.hpp"
#include "teleassist/core/csv.hpp"
#include "teleassist/operators/fitts.hpp"

namespace teleassist::operators {
namespace {


// phase indices; target: approach, insert, done
constexpr int kApproach = 0;
constexpr int kInsert = 1;
constexpr int kTargetDone = 2;
// valve: approach, reach, grasp, turn, release, retreat, done
constexpr int kReach = 1;
constexpr int kGrasp = 2;
constexpr int kTurn = 3;
constexpr int kRelease = 4;
constexpr int kRetreat = 5;
constexpr int kValveDone = 6;

constexpr const char* kTargetPhases[] = {"approach", "insert", "done"};
constexpr const char* kValvePhases[] = {"approach", "reach",   "grasp", "turn",
                                        "release",  "retreat", "done"};

// adaptation: strokes shorter than these are not judged for whether the remote followed them
constexpr double kShortestJudgedStroke_m = 0.005;
constexpr double kSmallestJudgedRotation_rad = 2.0 * M_PI / 180.0;

// relative spread of the tremor's sinusoids about the centre frequency (a band of ±15 %)
constexpr double kTremorSpread[] = {0.85, 1.0, 1.15};

Eigen::Vector3d AxisZ(const core::Quat4& q) { return core::QuatToRotation(q).col(2); }

// the smallest rotation taking `from` to `to`, applied on the left of q
core::Quat4 AlignZ(const core::Quat4& q, const Eigen::Vector3d& to) {
  const Eigen::Quaterniond align = Eigen::Quaterniond::FromTwoVectors(AxisZ(q), to);
  return core::QuatMultiply(core::FromEigen(align), q);
}

}  // namespace

void ScriptedOperator::Reset(const ScriptedOptions& options, const core::Pose& X_start,
                             std::uint64_t seed) {
  ValidateScriptedOptions(options);
  options_ = options;
  perception_ = options.perception;
  rng_.seed(seed);
  normal_.reset();
  failed_attempts_ = 0;
  corrections_ = 0;
  num_phases_ = options.task == teleop::TaskKind::kTarget ? 3 : 7;
  phase_ = kApproach;
  stage_ = Stage::kWaitView;
  stage_time_ = 0.0;
  via_corrections_ = 0;
  gripper_closed_ = false;
  on_arc_ = false;
  core::Pose start = X_start;
  start.q = core::QuatNormalized(X_start.q);
  stroke_.Set(start, start, 0.0, 0.0);
  goal_ = start;
  sensed_ = teleop::TaskObjects{};
  objects_ = sensed_;
  seen_ee_ = seen_at_stroke_ = start;
  stroke_delta_.setZero();
  stroke_rotation_.setZero();
  success_seen_ = false;
  unfollowed_ = 0;
  adapted_ = distrust_ = false;
  adapted_time_ = gave_up_time_ = -1.0;
  // tremor: kTremorComponents sinusoids per axis around the centre frequency, seeded phases;
  // the displacement's mean square is 3 · K · A² / 2 = rms²
  tremor_amplitude_ = options.imprecision.tremor_rms_m * std::sqrt(2.0 / (3.0 * kTremorComponents));
  std::uniform_real_distribution<double> uniform(0.0, 2.0 * M_PI);
  for (int k = 0; k < kTremorComponents; ++k) {
    tremor_frequency_[k] = kTremorSpread[k] * options.imprecision.tremor_frequency_hz;
  }
  for (auto& axis : tremor_phase_) {
    for (double& phase : axis) phase = uniform(rng_);
  }
  // mode switches: after-phase names resolved to indices
  const std::vector<std::string> names = ScriptedPhaseNames(options.task);
  std::vector<int> after(options.schedule.size(), -1);
  for (std::size_t i = 0; i < options.schedule.size(); ++i) {
    const std::string& a = options.schedule[i].after_phase;
    if (!a.empty()) {
      after[i] = static_cast<int>(std::find(names.begin(), names.end(), a) - names.begin());
    }
  }
  scheduler_.Reset(options.schedule, after);
  flip_grip_ = false;
  q_rest_ = start.q;
  reset_ = true;
}

const char* ScriptedOperator::PhaseName(int index) const {
  if (target()) return index >= 0 && index < 3 ? kTargetPhases[index] : "unknown";
  return index >= 0 && index < 7 ? kValvePhases[index] : "unknown";
}

int ScriptedOperator::NumPhases() const { return target() ? 3 : 7; }

core::Pose ScriptedOperator::Plan(double t) const {
  return on_arc_ ? arc_.PoseAt(t) : stroke_.PoseAt(t);
}

core::Pose ScriptedOperator::Goal(const core::Pose& now, const teleop::TaskObjects& objects) const {
  core::Pose goal = now;
  const double d = options_.approach_distance_m;
  if (target()) {
    // the tip onto the target (insert) or d before it along the target's z (approach)
    const Eigen::Vector3d z = AxisZ(objects.X_target.q);
    goal.q = AlignZ(now.q, z);
    goal.p = objects.X_target.p - (phase_ == kApproach ? d : 0.0) * z;
    return goal;
  }
  const Eigen::Vector3d z = AxisZ(objects.X_valve.q);
  switch (phase_) {
    case kApproach:
    case kReach: {
      // reach: the grip BeginPhase chose (ChooseFlippedGrip); approach: that grip as it will be
      // halfway through the turn, so that the reach rolls the hand about the axis into the grip
      // (wind-up, against the turn) and the turn brings it back through the approach orientation
      core::Pose grip;
      grip.q = Grip(flip_grip_, objects);
      goal.q = phase_ == kApproach
                   ? teleop::RotateAboutValveAxis(objects.X_valve, grip, 0.5 * TurnAngle(objects)).q
                   : grip.q;
      goal.p = objects.X_handle.p - (phase_ == kApproach ? d : 0.0) * z;
      break;
    }
    case kRetreat:
      goal.p = now.p - d * z;
      break;
    default:
      break;
  }
  return goal;
}

Eigen::Vector2d ScriptedOperator::Widths() const {
  const FittsOptions& f = options_.fitts;
  double w = f.approach_width_m;
  if (target() && phase_ == kInsert) w = f.insert_width_m;
  if (!target() && phase_ == kReach) w = f.grasp_width_m;
  return {w, target() ? f.orientation_width_rad : f.grip_width_rad};
}

Eigen::Vector2d ScriptedOperator::Tolerances() const {
  if (fitts()) return 0.5 * Widths();
  return {options_.tolerance_m, options_.tolerance_rad};
}

void ScriptedOperator::StartStroke(const core::Pose& goal, double t, bool react) {
  const core::Pose from = Plan(t);
  goal_ = goal;
  // end-point scatter and speed factor: 3 + 3 + 1 draws in this order, always
  core::Pose end = goal;
  const ImprecisionOptions& im = options_.imprecision;
  Eigen::Vector3d dp, dr;
  for (int i = 0; i < 3; ++i) dp(i) = Normal();
  for (int i = 0; i < 3; ++i) dr(i) = Normal();
  const double speed_factor = std::exp(im.speed_variation * Normal());
  // Fitts timing: σ = W / 5.79 per axis (fitts.hpp, Eq. F3: the effective width's 96 % hits in
  // space); speed timing: the configured scatter
  const Eigen::Vector2d w = Widths();
  const double sigma_p = fitts() ? w(0) / kEffectiveWidthPerStd3d : im.endpoint_scatter_m;
  const double sigma_r = fitts() ? w(1) / kEffectiveWidthPerStd3d : im.endpoint_scatter_rad;
  end.p += sigma_p * dp;
  end.q = core::QuatMultiply(core::QuatExp(sigma_r * dr), goal.q);
  MinJerkStroke probe;
  probe.Set(from, end, t, 0.0);
  const FittsOptions& f = options_.fitts;
  const double duration =
      fitts() ? speed_factor * std::max(FittsMovementTime(f.a_s, f.b_s_per_bit, probe.distance(), w(0)),
                                        FittsMovementTime(f.a_s, f.b_s_per_bit, probe.angle(), w(1)))
              : speed_factor * std::max({options_.min_move_s, probe.distance() / options_.speed_m_s,
                                         probe.angle() / options_.angular_speed_rad_s});
  const double t0 = t + (fitts() && react ? options_.reaction_s : 0.0);
  stroke_.Set(from, end, t0, duration);
  seen_at_stroke_ = seen_ee_;
  stroke_delta_ = end.p - from.p;
  stroke_rotation_ = core::QuatLog(core::QuatMultiply(end.q, core::QuatConjugate(from.q)));
  on_arc_ = false;
  stage_ = Stage::kMove;
}

void ScriptedOperator::StartTurn(double angle, const teleop::TaskObjects& objects, double t,
                                 bool react) {
  // along the handle's arc about the axis (the hinge turns about −z of the axis frame); Fitts:
  // D = |Δθ| against W = turn_width (the same ratio as the arc length against its width)
  const core::Pose from = Plan(t);
  const double factor = std::exp(options_.imprecision.speed_variation * Normal());
  const FittsOptions& f = options_.fitts;
  const double duration =
      fitts() ? factor * FittsMovementTime(f.a_s, f.b_s_per_bit, std::abs(angle), f.turn_width_rad)
              : factor * std::max(options_.min_move_s, std::abs(angle) / options_.turn_speed_rad_s);
  const double t0 = t + (fitts() && react ? options_.reaction_s : 0.0);
  arc_.Set(from, objects.X_valve.p, -AxisZ(objects.X_valve.q), angle, t0, duration);
  seen_at_stroke_ = seen_ee_;
  const core::Pose to = arc_.PoseAt(t0 + duration);
  stroke_delta_ = to.p - from.p;
  stroke_rotation_ = core::QuatLog(core::QuatMultiply(to.q, core::QuatConjugate(from.q)));
  on_arc_ = true;
  stage_ = Stage::kMove;
}

core::Quat4 ScriptedOperator::Grip(bool flipped, const teleop::TaskObjects& objects) const {
  // hand z along the valve axis frame's z; about it, the handle frame's rotation
  const core::Quat4 grip = AlignZ(objects.X_handle.q, AxisZ(objects.X_valve.q));
  return flipped ? core::QuatMultiply(grip, core::Quat4(0, 0, 0, 1)) : grip;
}

double ScriptedOperator::TurnAngle(const teleop::TaskObjects& objects) const {
  return options_.open_angle_rad - objects.valve_angle;
}


// End-state comfort (Rosenbaum et al. 1990: people take an awkward grasp so that the movement
// ends in a comfortable posture): of the two grips of the knob, the handle frame's rotation about
// the valve axis or that turned by π, the one whose orientation at the end of the turn, at the
// open angle, is nearer the hand's rest orientation (its orientation at the start, where the
// trial's start posture has every wrist joint well inside its range). The end of the turn does not
// depend on the initial angle, so every initial angle gets the same grip, and the turn ends with
// the wrist near rest; from the paper's initial angles (22.5° to 180°) the remote wrist stays
// within w0 ∈ [−2.3, 0.8], w2 ∈ [−1.5, 0.7] rad (limits ±3.059). The approach through the
// mid-turn orientation (Goal) keeps each stroke's rotation well below π: a single stroke from
// rest straight into the grip at 157.5° or 180° is a rotation of nearly π, whose direction flips
// with small changes and which the arm took with the forearm roll w0 into its limit. The rule it
// replaces (the grip nearest the hand at mid-turn) picked, from 135° to 180°, the other grip, which
// starts the turn with remote w2 at +1.6 to +2.3 rad and winds it, with w0, into the limits.
// Chosen once where the approach begins, kept for the reach.
bool ScriptedOperator::ChooseFlippedGrip() const {
  const double turn = TurnAngle(objects_);
  const auto end_similarity = [&](bool flipped) {
    core::Pose X;
    X.q = Grip(flipped, objects_);
    const core::Quat4 end = teleop::RotateAboutValveAxis(objects_.X_valve, X, turn).q;
    return std::abs(end.dot(q_rest_));  // |cos| of half the angle between them
  };
  return end_similarity(true) > end_similarity(false);
}

void ScriptedOperator::BeginPhase(double t) {
  via_corrections_ = 0;
  if ((target() && phase_ == kTargetDone) || (!target() && phase_ == kValveDone)) {
    // a failed state: the script is over but the feedback has not shown the task done
    if (options_.failed_state.enabled && !success_seen_) {
      FailAttempt(t);
      return;
    }
    stage_ = Stage::kDone;
    return;
  }
  if (target() || phase_ == kApproach || phase_ == kReach || phase_ == kRetreat) {
    if (!target() && phase_ == kApproach) flip_grip_ = ChooseFlippedGrip();
    StartStroke(Goal(Plan(t), objects_), t, false);
    return;
  }
  if (phase_ == kGrasp) {
    gripper_closed_ = true;
    stage_ = Stage::kGrip;
    stage_time_ = t;
    return;
  }
  if (phase_ == kTurn) {
    StartTurn(TurnAngle(objects_), objects_, t, false);
    return;
  }
  if (phase_ == kRelease) {
    // hold where the turn ended
    const core::Pose here = Plan(t);
    stroke_.Set(here, here, t, 0.0);
    on_arc_ = false;
    gripper_closed_ = false;
    stage_ = Stage::kRelease;
    stage_time_ = t;
  }
}

void ScriptedOperator::Proceed(double t) {
  if (fitts()) {
    stage_ = Stage::kReact;  // a person reacts to what it saw before it acts on it
    stage_time_ = t;
  } else {
    BeginPhase(t);
  }
}

void ScriptedOperator::Advance(double t) {
  scheduler_.PhaseCompleted(phase_);
  ++phase_;
  Proceed(t);
}

void ScriptedOperator::Relearn() {
  perception_.valve_angle_rad *= options_.relearn_factor;
  perception_.target_position *= options_.relearn_factor;
  perception_.target_rotation *= options_.relearn_factor;
  objects_ = teleop::Perceive(sensed_, perception_);
}

void ScriptedOperator::FailAttempt(double t) {
  ++failed_attempts_;
  if (options_.failed_state.enabled && failed_attempts_ > options_.failed_state.retries) {
    GiveUp(t);
    return;
  }
  // the assistance it let act did not get the task done: it corrects again from now on
  if (adapted_) distrust_ = true;
  adapted_ = false;
  Relearn();
  gripper_closed_ = false;
  phase_ = kApproach;
  // the objects as the operator now sees them (the newest view, its corrected belief)
  Proceed(t);
}

void ScriptedOperator::GiveUp(double t) {
  // it lets go and stops where it is
  const core::Pose here = Plan(t);
  stroke_.Set(here, here, t, 0.0);
  on_arc_ = false;
  gripper_closed_ = false;
  stage_ = Stage::kGaveUp;
  gave_up_time_ = t;
}

bool ScriptedOperator::FeedbackShows(const delay::Received<teleop::DownlinkPacket>& fb,
                                     double since) const {
  // the uplink latency is taken to equal the feedback's age (a symmetric link)
  return fb.has_packet && fb.send_time >= since + fb.age_s + options_.settle_s;
}

bool ScriptedOperator::WaitForRest(const delay::Received<teleop::DownlinkPacket>& fb, double t,
                                   double since, bool adapted_only) const {
  if (!(adapted_ || (fitts() && !adapted_only)) || !fb.has_packet) return false;
  const bool moving = fb.packet.V_ee.head<3>().norm() > options_.rest_speed_m_s ||
                      fb.packet.V_ee.tail<3>().norm() > options_.rest_rate_rad_s;
  return moving && t < since + options_.patience_s;
}

void ScriptedOperator::CheckFollowed(double t, const teleop::DownlinkPacket& seen) {
  const AdaptationOptions& a = options_.adaptation;
  if (a.unfollowed_strokes <= 0 || adapted_ || distrust_) return;
  // how far the remote went along the commanded move and rotation, as fractions of them
  const Eigen::Vector3d moved = seen.X_ee.p - seen_at_stroke_.p;
  const Eigen::Vector3d turned =
      core::QuatLog(core::QuatMultiply(seen.X_ee.q, core::QuatConjugate(seen_at_stroke_.q)));
  const double move2 = stroke_delta_.squaredNorm(), turn2 = stroke_rotation_.squaredNorm();
  const bool judge_move = move2 >= kShortestJudgedStroke_m * kShortestJudgedStroke_m;
  const bool judge_turn = turn2 >= kSmallestJudgedRotation_rad * kSmallestJudgedRotation_rad;
  const bool unfollowed = (judge_move && stroke_delta_.dot(moved) / move2 < a.follow_ratio) ||
                          (judge_turn && stroke_rotation_.dot(turned) / turn2 < a.follow_ratio);
  if (!unfollowed) return;
  if (++unfollowed_ >= a.unfollowed_strokes) {
    adapted_ = true;
    adapted_time_ = t;
  }
}

void ScriptedOperator::Correct(double t, const Eigen::Vector3d& e_p, const Eigen::Vector3d& e_r) {
  ++via_corrections_;
  ++corrections_;
  const int kept = via_corrections_;
  const core::Pose here = Plan(t);
  core::Pose shifted = here;
  shifted.p = here.p + e_p;
  shifted.q = core::QuatMultiply(core::QuatExp(e_r), here.q);
  const core::Pose keep_goal = goal_;
  StartStroke(shifted, t, true);
  goal_ = keep_goal;  // the via-point stays; the stroke aims at the shifted command
  via_corrections_ = kept;
}

void ScriptedOperator::EvaluateTurn(double t, const teleop::DownlinkPacket& seen) {
  if (seen.success) {
    Advance(t);
    return;
  }
  CheckFollowed(t, seen);
  // the valve is not open: turn on by what the view shows (view), or by the belief, looking again
  // when the belief says open (insist)
  if (view()) {
    Relearn();
  } else if (std::abs(objects_.valve_angle - options_.open_angle_rad) <= Tolerances()(1)) {
    Relearn();
  }
  // (an adapted operator turns on too: it stopped correcting strokes the remote did not follow,
  // but the valve it sees not open is a turn still to make, not a correction against the
  // assistance)
  if (via_corrections_ >= options_.max_corrections) {
    Advance(t);  // give up turning: release
    return;
  }
  ++via_corrections_;
  ++corrections_;
  const teleop::TaskObjects& objects = view() ? sensed_ : objects_;
  StartTurn(TurnAngle(objects), objects, t, true);
}

void ScriptedOperator::Evaluate(double t, const teleop::DownlinkPacket& seen) {
  const bool insert = target() && phase_ == kInsert;
  if (insert && seen.success) {
    Advance(t);
    return;
  }
  if (!target() && phase_ == kTurn) {
    EvaluateTurn(t, seen);
    return;
  }
  if (!target() && phase_ == kRetreat) {
    Advance(t);  // a retreat needs no precision
    return;
  }
  CheckFollowed(t, seen);
  // where the remote end-effector is against the via-point: in the operator's belief (insist) or
  // in the view of the remote scene (view)
  const core::Pose goal = view() ? Goal(Plan(t), sensed_) : goal_;
  const Eigen::Vector3d e_p = goal.p - seen.X_ee.p;
  const Eigen::Vector3d e_r =
      core::QuatLog(core::QuatMultiply(goal.q, core::QuatConjugate(seen.X_ee.q)));
  const Eigen::Vector2d tolerance = Tolerances();
  const bool off = e_p.norm() > tolerance(0) || e_r.norm() > tolerance(1);
  if (view() && phase_ == kApproach) {
    // what it accepts is the hand at the handle or the tool on the target: the approach point is
    // a waypoint of its own plan, not a relation it sees, so it goes on; seeing the hand off it
    // tells it that its belief may be wrong, and it looks again
    if (e_p.norm() > tolerance(0)) Relearn();
    Advance(t);
    return;
  }
  const bool can_correct = !adapted_ && via_corrections_ < options_.max_corrections;
  // on the target as it sees it, yet no success: it corrects by what it sees while it can
  if (((view() && insert) || off) && can_correct) {
    if (view()) Relearn();  // it looks again at the scene
    Correct(t, e_p, e_r);
    return;
  }
  if (insert) {
    FailAttempt(t);  // on the target as it believes, yet no success: look again
    return;
  }
  Advance(t);
}

core::Status ScriptedOperator::Step(const OperatorInput& input, OperatorOutput* output) {
  if (!reset_) return core::Status::kNotReset;
  const double t = input.time;
  if (!std::isfinite(t)) return core::Status::kNotFinite;
  static const delay::Received<teleop::DownlinkPacket> kNothing{};
  const delay::Received<teleop::DownlinkPacket>& fb =
      input.feedback != nullptr ? *input.feedback : kNothing;
  if (fb.has_packet) {
    sensed_ = fb.packet.objects;
    objects_ = teleop::Perceive(sensed_, perception_);
    seen_ee_ = fb.packet.X_ee;
    success_seen_ = success_seen_ || fb.packet.success;
  }
  switch (stage_) {
    case Stage::kWaitView:
      if (fb.has_packet) {
        stage_ = Stage::kReact;
        stage_time_ = t;
      }
      break;
    case Stage::kReact:
      if (t >= stage_time_ + options_.reaction_s) BeginPhase(t);
      break;
    case Stage::kMove: {
      const double end = on_arc_ ? arc_.end_time() : stroke_.end_time();
      if (t >= end) {
        stage_ = Stage::kSettle;
        stage_time_ = end;
      }
      break;
    }
    case Stage::kSettle:
      if (FeedbackShows(fb, stage_time_) && !WaitForRest(fb, t, stage_time_, false)) {
        Evaluate(t, fb.packet);
      }
      break;
    case Stage::kGrip:
      if (fb.has_packet && fb.send_time >= stage_time_ && fb.packet.grasped) {
        Advance(t);
      } else if (FeedbackShows(fb, stage_time_ + options_.grasp_timeout_s) &&
                 !WaitForRest(fb, t, stage_time_ + options_.grasp_timeout_s, true)) {
        FailAttempt(t);  // the hand missed the handle
      }
      break;
    case Stage::kRelease:
      if (FeedbackShows(fb, stage_time_) && !fb.packet.gripper_closed) Advance(t);
      break;
    case Stage::kDone:
    case Stage::kGaveUp:
      break;
  }

  // the plan plus tremor
  if (on_arc_) {
    arc_.Evaluate(t, &output->X_cmd, &output->V_cmd);
  } else {
    stroke_.Evaluate(t, &output->X_cmd, &output->V_cmd);
  }
  if (tremor_amplitude_ > 0.0) {
    for (int axis = 0; axis < 3; ++axis) {
      double x = 0.0, v = 0.0;
      for (int k = 0; k < kTremorComponents; ++k) {
        const double w = 2.0 * M_PI * tremor_frequency_[k];
        x += std::sin(w * t + tremor_phase_[axis][k]);
        v += w * std::cos(w * t + tremor_phase_[axis][k]);
      }
      output->X_cmd.p(axis) += tremor_amplitude_ * x;
      output->V_cmd(axis) += tremor_amplitude_ * v;
    }
  }
  output->gripper_closed = gripper_closed_;
  output->mode_request = scheduler_.Poll(t);
  output->done = stage_ == Stage::kDone;
  output->gave_up = stage_ == Stage::kGaveUp;
  output->adapted = adapted_;
  output->phase = phase_;
  return core::Status::kOk;
}

}  // namespace teleassist::operators
