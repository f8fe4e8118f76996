#include "teleassist/operators/scripted_operator.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "teleassist/core/config.hpp"
#include "teleassist/core/csv.hpp"

namespace teleassist::operators {
namespace {

constexpr double kDeg = M_PI / 180.0;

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

// relative spread of the tremor's sinusoids about the centre frequency (a band of ±15 %)
constexpr double kTremorSpread[] = {0.85, 1.0, 1.15};

Eigen::Vector3d AxisZ(const core::Quat4& q) { return core::QuatToRotation(q).col(2); }

// the smallest rotation taking `from` to `to`, applied on the left of q
core::Quat4 AlignZ(const core::Quat4& q, const Eigen::Vector3d& to) {
  const Eigen::Quaterniond align = Eigen::Quaterniond::FromTwoVectors(AxisZ(q), to);
  return core::QuatMultiply(core::FromEigen(align), q);
}

struct Problem {
  const char* key = nullptr;
  std::string what;
};

Problem Check(const ScriptedOptions& o) {
  const auto got = [](double v) { return ", got " + core::FormatNumber(v); };
  const auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
  const auto non_negative = [](double v) { return v >= 0.0 && std::isfinite(v); };
  if (!positive(o.speed_m_s)) return {"speed_m_s", "must be a speed > 0 m/s" + got(o.speed_m_s)};
  if (!positive(o.angular_speed_rad_s)) {
    return {"angular_speed_rad_s", "must be a rate > 0 rad/s" + got(o.angular_speed_rad_s)};
  }
  if (!non_negative(o.min_move_s)) {
    return {"min_move_s", "must be a time >= 0 s" + got(o.min_move_s)};
  }
  if (!positive(o.turn_speed_rad_s)) {
    return {"turn_speed_rad_s", "must be a rate > 0 rad/s" + got(o.turn_speed_rad_s)};
  }
  if (!non_negative(o.approach_distance_m)) {
    return {"approach_distance_m", "must be a distance >= 0 m" + got(o.approach_distance_m)};
  }
  if (!positive(o.tolerance_m)) {
    return {"tolerance_m", "must be a distance > 0 m" + got(o.tolerance_m)};
  }
  if (!positive(o.tolerance_rad)) {
    return {"tolerance_rad", "must be an angle > 0 rad" + got(o.tolerance_rad)};
  }
  if (!non_negative(o.reaction_s)) {
    return {"reaction_s", "must be a time >= 0 s" + got(o.reaction_s)};
  }
  if (!non_negative(o.settle_s)) return {"settle_s", "must be a time >= 0 s" + got(o.settle_s)};
  if (o.max_corrections < 0) {
    return {"max_corrections", "must be >= 0, got " + std::to_string(o.max_corrections)};
  }
  if (!non_negative(o.grasp_timeout_s)) {
    return {"grasp_timeout_s", "must be a time >= 0 s" + got(o.grasp_timeout_s)};
  }
  if (!(o.relearn_factor >= 0.0 && o.relearn_factor <= 1.0)) {
    return {"relearn_factor", "must be in [0, 1]" + got(o.relearn_factor)};
  }
  if (!std::isfinite(o.open_angle_rad)) return {"open_angle_rad", "must be finite"};
  const ImprecisionOptions& i = o.imprecision;
  if (!non_negative(i.endpoint_scatter_m)) {
    return {"endpoint_scatter_m", "must be a std >= 0 m" + got(i.endpoint_scatter_m)};
  }
  if (!non_negative(i.endpoint_scatter_rad)) {
    return {"endpoint_scatter_rad", "must be a std >= 0 rad" + got(i.endpoint_scatter_rad)};
  }
  if (!non_negative(i.tremor_rms_m)) {
    return {"tremor_rms_m", "must be an RMS >= 0 m" + got(i.tremor_rms_m)};
  }
  if (!positive(i.tremor_frequency_hz)) {
    return {"tremor_frequency_hz", "must be a frequency > 0 Hz" + got(i.tremor_frequency_hz)};
  }
  if (!non_negative(i.speed_variation)) {
    return {"speed_variation", "must be a std >= 0" + got(i.speed_variation)};
  }
  if (!o.perception.target_position.allFinite() || !o.perception.target_rotation.allFinite() ||
      !std::isfinite(o.perception.valve_angle_rad)) {
    return {"perception", "must be finite"};
  }
  return {};
}

bool IsImprecisionKey(const char* key) {
  const std::string k = key;
  return k == "endpoint_scatter_m" || k == "endpoint_scatter_rad" || k == "tremor_rms_m" ||
         k == "tremor_frequency_hz" || k == "speed_variation";
}

}  // namespace

void ValidateScriptedOptions(const ScriptedOptions& options) {
  const Problem p = Check(options);
  if (p.key != nullptr) {
    throw std::invalid_argument(std::string("ScriptedOperator: ") + p.key + " " + p.what);
  }
  const std::vector<std::string> phases = ScriptedPhaseNames(options.task);
  for (const ModeSwitch& s : options.schedule) {
    if (s.after_phase.empty()) {
      if (!(s.time_s >= 0.0)) {
        throw std::invalid_argument("ScriptedOperator: a mode switch needs time_s >= 0 or after");
      }
    } else if (std::find(phases.begin(), phases.end(), s.after_phase) == phases.end()) {
      throw std::invalid_argument("ScriptedOperator: a mode switch after unknown phase '" +
                                  s.after_phase + "'");
    }
  }
}

std::vector<std::string> ScriptedPhaseNames(teleop::TaskKind task) {
  if (task == teleop::TaskKind::kTarget) {
    return {std::begin(kTargetPhases), std::end(kTargetPhases)};
  }
  return {std::begin(kValvePhases), std::end(kValvePhases)};
}

ScriptedOptions ParseScriptedOptions(const core::ConfigNode& node, teleop::TaskKind task) {
  ScriptedOptions o;
  o.task = task;
  if (node.IsNull()) return o;
  node.ExpectKeys({"perception", "speed_m_s", "angular_speed_rad_s", "min_move_s",
                   "turn_speed_rad_s", "approach_distance_m", "tolerance_m", "tolerance_rad",
                   "reaction_s", "settle_s", "max_corrections", "grasp_timeout_s", "relearn_factor",
                   "imprecision", "schedule"});
  if (node.Has("perception") && !node.Child("perception").IsNull()) {
    const core::ConfigNode p = node.Child("perception");
    p.ExpectKeys({"valve_angle_deg", "target_position", "target_rotation_deg"});
    o.perception.valve_angle_rad = p.GetDouble("valve_angle_deg", 0.0) * kDeg;
    o.perception.target_position =
        p.GetVector("target_position", Eigen::VectorXd(Eigen::Vector3d::Zero()));
    if (p.Has("target_position")) o.perception.target_position = p.GetVector("target_position", 3);
    if (p.Has("target_rotation_deg")) {
      o.perception.target_rotation = p.GetVector("target_rotation_deg", 3) * kDeg;
    }
  }
  o.speed_m_s = node.GetDouble("speed_m_s", o.speed_m_s);
  o.angular_speed_rad_s = node.GetDouble("angular_speed_rad_s", o.angular_speed_rad_s);
  o.min_move_s = node.GetDouble("min_move_s", o.min_move_s);
  o.turn_speed_rad_s = node.GetDouble("turn_speed_rad_s", o.turn_speed_rad_s);
  o.approach_distance_m = node.GetDouble("approach_distance_m", o.approach_distance_m);
  o.tolerance_m = node.GetDouble("tolerance_m", o.tolerance_m);
  o.tolerance_rad = node.GetDouble("tolerance_rad", o.tolerance_rad);
  o.reaction_s = node.GetDouble("reaction_s", o.reaction_s);
  o.settle_s = node.GetDouble("settle_s", o.settle_s);
  o.max_corrections = node.GetInt("max_corrections", o.max_corrections);
  o.grasp_timeout_s = node.GetDouble("grasp_timeout_s", o.grasp_timeout_s);
  o.relearn_factor = node.GetDouble("relearn_factor", o.relearn_factor);
  const bool has_imprecision = node.Has("imprecision") && !node.Child("imprecision").IsNull();
  if (has_imprecision) {
    const core::ConfigNode i = node.Child("imprecision");
    i.ExpectKeys({"endpoint_scatter_m", "endpoint_scatter_rad", "tremor_rms_m",
                  "tremor_frequency_hz", "speed_variation"});
    ImprecisionOptions& m = o.imprecision;
    m.endpoint_scatter_m = i.GetDouble("endpoint_scatter_m", m.endpoint_scatter_m);
    m.endpoint_scatter_rad = i.GetDouble("endpoint_scatter_rad", m.endpoint_scatter_rad);
    m.tremor_rms_m = i.GetDouble("tremor_rms_m", m.tremor_rms_m);
    m.tremor_frequency_hz = i.GetDouble("tremor_frequency_hz", m.tremor_frequency_hz);
    m.speed_variation = i.GetDouble("speed_variation", m.speed_variation);
  }
  const Problem problem = Check(o);
  if (problem.key != nullptr) {
    // at the offending key when the file gives it, else at the section
    const bool nested = IsImprecisionKey(problem.key);
    if (nested && has_imprecision && node.Child("imprecision").Has(problem.key)) {
      node.Child("imprecision").Child(problem.key).Fail(problem.what);
    }
    if (!nested && node.Has(problem.key)) node.Child(problem.key).Fail(problem.what);
    node.Fail(std::string(problem.key) + " " + problem.what);
  }
  if (node.Has("schedule"))
    o.schedule = ParseModeSchedule(node.Child("schedule"), ScriptedPhaseNames(task));
  return o;
}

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
  if (options_.task == teleop::TaskKind::kTarget) {
    return index >= 0 && index < 3 ? kTargetPhases[index] : "unknown";
  }
  return index >= 0 && index < 7 ? kValvePhases[index] : "unknown";
}

int ScriptedOperator::NumPhases() const {
  return options_.task == teleop::TaskKind::kTarget ? 3 : 7;
}

core::Pose ScriptedOperator::Plan(double t) const {
  return on_arc_ ? arc_.PoseAt(t) : stroke_.PoseAt(t);
}

core::Pose ScriptedOperator::Goal(double t) const {
  const core::Pose now = Plan(t);
  core::Pose goal = now;
  const double d = options_.approach_distance_m;
  if (options_.task == teleop::TaskKind::kTarget) {
    // the tip onto the target (insert) or d before it along the target's z (approach)
    const Eigen::Vector3d z = AxisZ(objects_.X_target.q);
    goal.q = AlignZ(now.q, z);
    goal.p = objects_.X_target.p - (phase_ == kApproach ? d : 0.0) * z;
    return goal;
  }
  const Eigen::Vector3d z = AxisZ(objects_.X_valve.q);
  switch (phase_) {
    case kApproach:
    case kReach: {
      // reach: the grip BeginPhase chose (ChooseFlippedGrip); approach: that grip as it will be
      // halfway through the turn, so that the reach rolls the hand about the axis into the grip
      // (wind-up, against the turn) and the turn brings it back through the approach orientation
      core::Pose grip;
      grip.q = Grip(flip_grip_);
      goal.q = phase_ == kApproach
                   ? teleop::RotateAboutValveAxis(objects_.X_valve, grip, 0.5 * TurnAngle()).q
                   : grip.q;
      goal.p = objects_.X_handle.p - (phase_ == kApproach ? d : 0.0) * z;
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

void ScriptedOperator::StartStroke(const core::Pose& goal, double t) {
  const core::Pose from = Plan(t);
  goal_ = goal;
  // end-point scatter and speed factor: 3 + 3 + 1 draws in this order, always
  core::Pose end = goal;
  const ImprecisionOptions& im = options_.imprecision;
  Eigen::Vector3d dp, dr;
  for (int i = 0; i < 3; ++i) dp(i) = Normal();
  for (int i = 0; i < 3; ++i) dr(i) = Normal();
  const double speed_factor = std::exp(im.speed_variation * Normal());
  end.p += im.endpoint_scatter_m * dp;
  end.q = core::QuatMultiply(core::QuatExp(im.endpoint_scatter_rad * dr), goal.q);
  MinJerkStroke probe;
  probe.Set(from, end, t, 0.0);
  const double duration =
      speed_factor * std::max({options_.min_move_s, probe.distance() / options_.speed_m_s,
                               probe.angle() / options_.angular_speed_rad_s});
  stroke_.Set(from, end, t, duration);
  on_arc_ = false;
  stage_ = Stage::kMove;
}

core::Quat4 ScriptedOperator::Grip(bool flipped) const {
  // hand z along the valve axis frame's z; about it, the perceived handle frame's rotation
  const core::Quat4 grip = AlignZ(objects_.X_handle.q, AxisZ(objects_.X_valve.q));
  return flipped ? core::QuatMultiply(grip, core::Quat4(0, 0, 0, 1)) : grip;
}

double ScriptedOperator::TurnAngle() const {
  return options_.open_angle_rad - objects_.valve_angle;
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
  const double turn = TurnAngle();
  const auto end_similarity = [&](bool flipped) {
    core::Pose X;
    X.q = Grip(flipped);
    const core::Quat4 end = teleop::RotateAboutValveAxis(objects_.X_valve, X, turn).q;
    return std::abs(end.dot(q_rest_));  // |cos| of half the angle between them
  };
  return end_similarity(true) > end_similarity(false);
}

void ScriptedOperator::BeginPhase(double t) {
  via_corrections_ = 0;
  const bool target = options_.task == teleop::TaskKind::kTarget;
  if ((target && phase_ == kTargetDone) || (!target && phase_ == kValveDone)) {
    stage_ = Stage::kDone;
    return;
  }
  if (target || phase_ == kApproach || phase_ == kReach || phase_ == kRetreat) {
    if (!target && phase_ == kApproach) flip_grip_ = ChooseFlippedGrip();
    StartStroke(Goal(t), t);
    return;
  }
  if (phase_ == kGrasp) {
    gripper_closed_ = true;
    stage_ = Stage::kGrip;
    stage_time_ = t;
    return;
  }
  if (phase_ == kTurn) {
    // along the handle's arc about the perceived axis (the hinge turns about −z of the axis frame)
    const core::Pose from = Plan(t);
    const Eigen::Vector3d axis = -AxisZ(objects_.X_valve.q);
    const double angle = TurnAngle();
    const double duration =
        std::exp(options_.imprecision.speed_variation * Normal()) *
        std::max(options_.min_move_s, std::abs(angle) / options_.turn_speed_rad_s);
    arc_.Set(from, objects_.X_valve.p, axis, angle, t, duration);
    on_arc_ = true;
    stage_ = Stage::kMove;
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

void ScriptedOperator::Advance(double t) {
  scheduler_.PhaseCompleted(phase_);
  ++phase_;
  BeginPhase(t);
}

void ScriptedOperator::Relearn() {
  perception_.valve_angle_rad *= options_.relearn_factor;
  perception_.target_position *= options_.relearn_factor;
  perception_.target_rotation *= options_.relearn_factor;
  objects_ = teleop::Perceive(sensed_, perception_);
}

void ScriptedOperator::FailAttempt(double t) {
  ++failed_attempts_;
  Relearn();
  gripper_closed_ = false;
  phase_ = kApproach;
  // the objects as the operator now sees them (the newest view, its corrected belief)
  BeginPhase(t);
}

bool ScriptedOperator::FeedbackShows(const delay::Received<teleop::DownlinkPacket>& fb,
                                     double since) const {
  // the uplink latency is taken to equal the feedback's age (a symmetric link)
  return fb.has_packet && fb.send_time >= since + fb.age_s + options_.settle_s;
}

void ScriptedOperator::Evaluate(double t, const teleop::DownlinkPacket& seen) {
  const bool target = options_.task == teleop::TaskKind::kTarget;
  if (target && phase_ == kInsert && seen.success) {
    Advance(t);
    return;
  }
  if (!target && phase_ == kTurn) {
    if (seen.success) {
      Advance(t);
      return;
    }
    // the valve looks open but is not: look again; turn on while corrections remain
    if (std::abs(objects_.valve_angle - options_.open_angle_rad) <= options_.tolerance_rad) {
      Relearn();
    }
    if (via_corrections_ >= options_.max_corrections) {
      Advance(t);  // give up turning: release
      return;
    }
    ++via_corrections_;
    ++corrections_;
    const double angle = TurnAngle();
    const core::Pose from = Plan(t);
    const double duration =
        std::exp(options_.imprecision.speed_variation * Normal()) *
        std::max(options_.min_move_s, std::abs(angle) / options_.turn_speed_rad_s);
    arc_.Set(from, objects_.X_valve.p, -AxisZ(objects_.X_valve.q), angle, t, duration);
    on_arc_ = true;
    stage_ = Stage::kMove;
    return;
  }
  if (!target && phase_ == kRetreat) {
    Advance(t);  // a retreat needs no precision
    return;
  }
  // where the remote end-effector is against where it should be, in the perceived frames
  const Eigen::Vector3d e_p = goal_.p - seen.X_ee.p;
  const Eigen::Vector3d e_r =
      core::QuatLog(core::QuatMultiply(goal_.q, core::QuatConjugate(seen.X_ee.q)));
  const bool off = e_p.norm() > options_.tolerance_m || e_r.norm() > options_.tolerance_rad;
  if (off && via_corrections_ < options_.max_corrections) {
    ++via_corrections_;
    ++corrections_;
    const int kept = via_corrections_;
    const core::Pose here = Plan(t);
    core::Pose shifted = here;
    shifted.p = here.p + e_p;
    shifted.q = core::QuatMultiply(core::QuatExp(e_r), here.q);
    const core::Pose keep_goal = goal_;
    StartStroke(shifted, t);
    goal_ = keep_goal;  // the via-point stays; the stroke aims at the shifted command
    via_corrections_ = kept;
    return;
  }
  if (target && phase_ == kInsert) {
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
      if (FeedbackShows(fb, stage_time_)) Evaluate(t, fb.packet);
      break;
    case Stage::kGrip:
      if (fb.has_packet && fb.send_time >= stage_time_ && fb.packet.grasped) {
        Advance(t);
      } else if (FeedbackShows(fb, stage_time_ + options_.grasp_timeout_s)) {
        FailAttempt(t);  // the hand missed the handle
      }
      break;
    case Stage::kRelease:
      if (FeedbackShows(fb, stage_time_) && !fb.packet.gripper_closed) Advance(t);
      break;
    case Stage::kDone:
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
  output->phase = phase_;
  return core::Status::kOk;
}

}  // namespace teleassist::operators
