#pragma once
/// @file
/// A model of a person doing the task from what they perceive (issue 8): it sees the remote arm and
/// the objects only through the downlink, its belief of the object poses may be wrong
/// (teleop::PerceptionError), and it moves in minimum-jerk strokes through task via-points in the
/// perceived frames, correcting in move-and-wait fashion.
///
/// Phases. Target task: approach (tool tip to approach_distance above the perceived target, tool
/// axis along the target's z), insert (onto the target), done. Valve task: approach (hand
/// approach_distance back along the valve axis from the perceived handle, hand z along the axis),
/// reach (onto the handle), grasp (close the gripper, wait until the feedback shows the grasp),
/// turn (along the handle's arc, about the perceived axis, to the open angle), release (open),
/// retreat (back along the axis), done.
///
/// Move and wait: every stroke is a minimum-jerk path (operators/min_jerk.hpp) of duration
/// max(min_move_s, distance / speed, angle / angular_speed) (× a seeded speed factor); the turn is
/// a minimum-jerk arc about the perceived axis of duration max(min_move_s, |Δθ| / turn_speed). A
/// person sees the remote through a delayed view and knows its lag from the video, so the operator
/// takes the uplink latency to equal the age of the feedback it holds (a symmetric link) and, when
/// a stroke ends at t_e, waits until it holds feedback sent at or after t_e + age + settle_s (the
/// remote has had the whole stroke and settle_s to follow it: about one round trip after t_e). It
/// then compares, in its perceived frames, where the remote end-effector is with where it should
/// be; beyond tolerance_m (or tolerance_rad in orientation) it makes a corrective stroke (commanded
/// pose shifted by the perceived error), at most max_corrections times per via-point, then goes on.
/// A grasp that the feedback does not show within grasp_timeout_s after it should (the hand missed
/// the handle), or an insert after which the feedback shows no success, is a failed attempt: the
/// operator re-estimates (its perception error shrinks by relearn_factor: the person looks again at
/// the delayed view), opens the gripper and goes back to approach. After a turn the operator checks
/// the feedback's success; while the valve looks open to it but is not, it re-estimates and turns
/// on (corrective turns, counted as corrections). So delay costs time as it does for people, and a
/// wrong belief is corrected from the delayed view or the trial runs out of time.
///
/// Grasp orientation (valve): the hand frame's z along the valve axis frame's z (pointing away from
/// the robot into the wheel), the rotation about that axis as the perceived handle frame gives it
/// or that turned by π (the knob's two grips), chosen for end-state comfort: the one whose
/// orientation at the end of the turn is nearer the hand's rest orientation (X_start), the same
/// grip for every initial angle. The approach takes the hand to the grip's mid-turn orientation,
/// the reach rolls it about the axis into the grip (against the turn, at most half of it), and
/// during the turn the hand rotates with the handle along the arc, back through the approach
/// orientation to the end one. Target task: the end-effector
/// frame is the screwdriver tip (z along the shaft); the command is the tip pose with z along the
/// perceived target's z, the roll about it kept from the current command (the smallest rotation).
///
/// Human imprecision, seeded: end-point scatter (Gaussian, per stroke end), tremor (band-limited
/// noise: a sum of sinusoids around tremor_frequency_hz with seeded phases, RMS tremor_rms_m),
/// speed variation (stroke duration × exp(N(0, speed_variation²))). Random numbers come from one
/// std::mt19937_64 seeded in Reset(), drawn in a fixed order (the tremor phases in Reset(), then
/// per stroke 3 position, 3 rotation and 1 speed draws), so a seed gives the same command stream.

#include <cstdint>
#include <random>
#include <string_view>
#include <vector>

#include "teleassist/operators/min_jerk.hpp"
#include "teleassist/operators/mode_scheduler.hpp"
#include "teleassist/operators/operator.hpp"
#include "teleassist/teleop/task.hpp"

namespace teleassist::core {
class ConfigNode;
}

namespace teleassist::operators {

struct ImprecisionOptions {
  double endpoint_scatter_m = 0.0;    ///< std of each stroke's end position, per axis (m)
  double endpoint_scatter_rad = 0.0;  ///< std of each stroke's end orientation, per axis (rad)
  double tremor_rms_m = 0.0;          ///< RMS of the tremor displacement (m)
  double tremor_frequency_hz = 8.0;   ///< centre of the tremor band (physiological: 8–12 Hz)
  double speed_variation = 0.0;       ///< std of log(stroke duration factor)
};

/// What the operator accepts as a via-point reached (issue 20; docs/OPERATOR.md).
enum class Acceptance : int {
  /// Its own belief: the remote hand, as the feedback shows it, at the via-point placed in the
  /// objects as the operator perceives them (teleop::Perceive); it corrects toward that belief.
  kInsist = 0,
  /// What it sees: the remote hand at the via-point of the objects as the feedback shows them
  /// (the delayed view of the remote scene), the grasp and success as the feedback shows them; it
  /// corrects by the error it sees and looks again at the scene (its belief error ×
  /// relearn_factor).
  kView = 1,
};
std::string_view AcceptanceName(Acceptance a);  ///< "insist", "view"

/// How stroke durations are chosen.
enum class Timing : int {
  kSpeed = 0,  ///< max(min_move_s, distance / speed_m_s, angle / angular_speed_rad_s)
  /// Fitts' law (Shannon form) per stroke, MT = a + b log2(D / W + 1), from the via-point's width
  /// W; the end point scatters with σ = W / 5.79 per axis (fitts.hpp, Eq. F3), and the operator
  /// reacts (reaction_s) before every stroke that follows what it saw.
  kFitts = 1,
};
std::string_view TimingName(Timing t);  ///< "speed", "fitts"

/// Fitts' law constants and the widths W of the via-points (Timing::kFitts; docs/OPERATOR.md).
/// The widths also set, under kFitts, the tolerance of the acceptance test: W / 2.
struct FittsOptions {
  double a_s = 0.46;           ///< intercept a (s)
  double b_s_per_bit = 0.347;  ///< slope b (s/bit): 1 / 2.88 bits/s, a replica-master teleoperator
  double approach_width_m = 0.04;  ///< the approach point (free space before the handle / target)
  double grasp_width_m = 0.04;     ///< the handle: the grasp's capture (2 × the 2 cm tolerance)
  double insert_width_m = 0.02;    ///< the target: 2 × the 1 cm success tolerance
  double orientation_width_rad = 0.5235987755982988;  ///< target: 30°, 2 × its 15° axis tolerance
  /// Valve: the grip's orientation, 10°: 2 × the valve's 5° angle tolerance (the grip turns with
  /// the handle, so an error about the axis shows as the same angle of the wheel).
  double grip_width_rad = 0.17453292519943295;
  double turn_width_rad = 0.17453292519943295;  ///< 10°: 2 × the valve's 5° open tolerance
};

/// How soon an operator stops correcting when the remote arm does not follow its strokes (the
/// assistance at work): after `unfollowed_strokes` strokes whose commanded displacement the remote
/// followed by less than `follow_ratio` (seen in the feedback, along the commanded direction), it
/// makes no more corrective strokes and accepts each via-point as it is (it still turns the valve
/// on while it sees it not open: that is a turn to make, not a correction), and it waits for the
/// remote arm to come to rest (ScriptedOptions::rest_speed_m_s) before it judges a grasp failed.
/// When an attempt then fails (the assistance it let act did not get the task done), it corrects
/// again and does not adapt again in that trial.
/// A stroke counts when it commands a move of >= 5 mm or a rotation of >= 2°: the fraction followed
/// is the seen change projected on the commanded one, position and rotation each; either under
/// `follow_ratio` is unfollowed. 0 never adapts.
struct AdaptationOptions {
  int unfollowed_strokes = 0;
  double follow_ratio = 0.5;
};

/// A failed state (issue 20): the operator notices from the feedback that the task is not done and
/// retries, or gives up. Enabled: when its script ends without having seen success, or a grasp or
/// an insert fails, it starts a new attempt (from the approach, its belief error × relearn_factor)
/// while it has `retries` left, else it gives up (OperatorOutput::gave_up; the trial ends). Off
/// (today's operator): failed grasps and inserts retry without limit and the end of the script is
/// `done` whatever the feedback shows.
struct FailedStateOptions {
  bool enabled = false;
  int retries = 2;  ///< new attempts after the first
};

struct ScriptedOptions {
  teleop::TaskKind task = teleop::TaskKind::kValve;
  teleop::PerceptionError perception;  ///< what the operator believes wrongly
  Acceptance acceptance = Acceptance::kInsist;
  Timing timing = Timing::kSpeed;
  double speed_m_s = 0.12;            ///< mean hand speed of a stroke
  double angular_speed_rad_s = 0.8;   ///< mean hand rotation speed of a stroke
  double min_move_s = 1.0;            ///< shortest stroke (a precise docking move)
  double turn_speed_rad_s = 0.5;      ///< valve turning speed (rad of valve angle per second)
  FittsOptions fitts;                 ///< Timing::kFitts
  double approach_distance_m = 0.08;  ///< approach pose offset along the grasp / tool axis
  double tolerance_m = 0.008;         ///< perceived error that triggers a correction (kSpeed)
  double tolerance_rad = 0.05;        ///< same in orientation, and in valve angle after a turn
  double reaction_s = 0.3;            ///< from a view to the stroke it prompts (kSpeed: the first)
  double settle_s = 0.3;              ///< feedback must be this recent past the stroke end
  /// Under kFitts (and once adapted), the operator judges what it sees only when the remote arm
  /// looks at rest: slower than rest_speed_m_s and rest_rate_rad_s, or patience_s after it could
  /// first have judged (a person waits for the arm to stop; move and wait).
  double rest_speed_m_s = 0.03;
  double rest_rate_rad_s = 0.1;
  double patience_s = 10.0;
  int max_corrections = 4;       ///< per via-point
  double grasp_timeout_s = 1.0;  ///< wait for the grasp to show, past the round trip
  double relearn_factor = 0.5;   ///< perception error × this after a failed attempt
  double open_angle_rad = 0.0;   ///< valve: the angle the operator turns to (from the trial)
  AdaptationOptions adaptation;
  FailedStateOptions failed_state;
  ImprecisionOptions imprecision;
  std::vector<ModeSwitch> schedule;
};

/// @throws std::invalid_argument naming the field when an option is out of range (the ranges the
/// parser enforces: speeds, turn speed, tolerances, Fitts' slope and widths > 0; times, distances,
/// scatter, tremor and speed variation >= 0; max_corrections, unfollowed_strokes, retries >= 0;
/// relearn_factor in [0, 1]; follow_ratio in (0, 1]; tremor frequency > 0; under timing fitts no
/// endpoint_scatter, which the widths give).
void ValidateScriptedOptions(const ScriptedOptions& options);

/// Phase names of a task, in order: target — approach, insert, done; valve — approach, reach,
/// grasp, turn, release, retreat, done.
std::vector<std::string> ScriptedPhaseNames(teleop::TaskKind task);

/// Reads a `scripted:` operator config section (every ScriptedOptions field by its name;
/// `acceptance: insist | view`, `timing: speed | fitts`; perception under `perception:
/// {valve_angle_deg, target_position, target_rotation_deg}`, Fitts' constants and widths under
/// `fitts: {a_s, b_s_per_bit, approach_width_m, grasp_width_m, insert_width_m,
/// orientation_width_deg, turn_width_deg}`, `adaptation: {unfollowed_strokes, follow_ratio}`,
/// `failed_state: {enabled, retries, rest_speed_m_s, patience_s}`, imprecision under
/// `imprecision:`, mode switches under `schedule: [{time_s: 2.0, mode: sc}, {after: approach, mode:
/// ac}]`, `after` naming a phase of `task`). Every key optional; unknown keys and out-of-range
/// values are ConfigErrors naming file:line:col. `task` and `open_angle_rad` come from the trial,
/// not from this section. A schedule's modes are names of `modes` (the trial passes the engine's
/// registry, so any registered mode can be requested).
ScriptedOptions ParseScriptedOptions(const core::ConfigNode& node, teleop::TaskKind task,
                                     const teleop::ModeNames& modes = teleop::PaperModeNames());

class ScriptedOperator final : public Operator {
 public:
  /// Preallocates; starts in the first phase with the command at `X_start` (the remote end-effector
  /// pose at t = 0, which the operator sees on the first frame). @throws std::invalid_argument on a
  /// bad option.
  void Reset(const ScriptedOptions& options, const core::Pose& X_start, std::uint64_t seed);
  core::Status Step(const OperatorInput& input, OperatorOutput* output) override;
  const char* PhaseName(int index) const override;
  int NumPhases() const override;

  /// Number of failed attempts (grasps that did not hold, target strokes without success, and
  /// with a failed state, scripts that ended without success in view).
  int failed_attempts() const { return failed_attempts_; }
  /// Corrective strokes made so far.
  int corrections() const { return corrections_; }
  /// The perception error the operator holds now (shrinks after failed attempts).
  const teleop::PerceptionError& perception() const { return perception_; }
  /// Strokes the remote arm was seen not to follow (adaptation).
  int unfollowed_strokes() const { return unfollowed_; }
  /// Whether it has adapted (stopped correcting; false again after a failed attempt), and when it
  /// first did (−1: never).
  bool adapted() const { return adapted_; }
  double adapted_time() const { return adapted_time_; }
  /// Whether it gave up (failed state with no retries left), and when (−1: not).
  bool gave_up() const { return stage_ == Stage::kGaveUp; }
  double gave_up_time() const { return gave_up_time_; }

 private:
  enum class Stage { kWaitView, kReact, kMove, kSettle, kGrip, kRelease, kDone, kGaveUp };
  static constexpr int kTremorComponents = 3;

  bool target() const { return options_.task == teleop::TaskKind::kTarget; }
  bool fitts() const { return options_.timing == Timing::kFitts; }
  bool view() const { return options_.acceptance == Acceptance::kView; }
  /// The command (without tremor) at t: the current stroke or arc.
  core::Pose Plan(double t) const;
  /// The via-point of the current phase in `objects` (the perceived ones: the operator's belief;
  /// the sensed ones: what the view shows), for a hand at `now`.
  core::Pose Goal(const core::Pose& now, const teleop::TaskObjects& objects) const;
  /// Valve: the grasp orientation on the handle of `objects` (hand z along the axis), `flipped`:
  /// that turned by π about the hand axis (the other grip of the knob).
  core::Quat4 Grip(bool flipped, const teleop::TaskObjects& objects) const;
  /// Valve: the turn still to make in `objects`, open angle − their angle (rad).
  double TurnAngle(const teleop::TaskObjects& objects) const;
  /// Valve: whether to take the flipped grip (end-state comfort: the grip nearer the rest
  /// orientation at the end of the turn).
  bool ChooseFlippedGrip() const;
  /// The current via-point's widths W (position m, orientation rad): Timing::kFitts.
  Eigen::Vector2d Widths() const;
  /// The acceptance tolerance (position m, orientation rad): W / 2 under kFitts, else tolerance_*.
  Eigen::Vector2d Tolerances() const;
  /// Stroke from the current command to `goal` (+ scatter), starting at t (+ the reaction time
  /// under kFitts when `react`).
  void StartStroke(const core::Pose& goal, double t, bool react);
  /// A turn of `angle` about the valve axis of `objects`, from the current command, starting at t.
  void StartTurn(double angle, const teleop::TaskObjects& objects, double t, bool react);
  void BeginPhase(double t);
  /// On to the next phase: at once (kSpeed) or after the reaction time (kFitts).
  void Proceed(double t);
  void Advance(double t);
  void FailAttempt(double t);
  void GiveUp(double t);
  void Relearn();
  void Evaluate(double t, const teleop::DownlinkPacket& seen);
  void EvaluateTurn(double t, const teleop::DownlinkPacket& seen);
  /// Adaptation: whether the remote followed the last stroke as far as the feedback shows.
  void CheckFollowed(double t, const teleop::DownlinkPacket& seen);
  /// A corrective stroke by the seen error (e_p, e_r), the via-point kept.
  void Correct(double t, const Eigen::Vector3d& e_p, const Eigen::Vector3d& e_r);
  bool FeedbackShows(const delay::Received<teleop::DownlinkPacket>& fb, double since) const;
  /// The remote arm seen moving, within patience since `since`, under kFitts or once adapted
  /// (`adapted_only`: once adapted only): wait for it to come to rest.
  bool WaitForRest(const delay::Received<teleop::DownlinkPacket>& fb, double t, double since,
                   bool adapted_only) const;
  double Normal() { return normal_(rng_); }

  ScriptedOptions options_;
  teleop::PerceptionError perception_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  int failed_attempts_ = 0;
  int corrections_ = 0;
  bool flip_grip_ = false;  // valve: the knob grip turned by π about the hand axis
  core::Quat4 q_rest_ = core::Quat4(1, 0, 0, 0);  // the hand's rest orientation (X_start)
  // the state machine (fixed-size members only: no allocation in Step)
  bool reset_ = false;
  int phase_ = 0;
  int num_phases_ = 0;
  Stage stage_ = Stage::kWaitView;
  double stage_time_ = 0.0;  // when the current wait began (view, stroke end, grip, release)
  int via_corrections_ = 0;  // corrective moves at the current via-point
  bool gripper_closed_ = false;
  bool on_arc_ = false;
  MinJerkStroke stroke_;
  MinJerkArc arc_;
  core::Pose goal_;              // the current via-point (perceived, without scatter)
  teleop::TaskObjects sensed_;   // the objects in the newest feedback (as the remote sensed them)
  teleop::TaskObjects objects_;  // the same as the operator perceives them (perception_)
  // what the feedback showed: the remote hand now and when the last stroke began, success
  core::Pose seen_ee_, seen_at_stroke_;
  Eigen::Vector3d stroke_delta_ = Eigen::Vector3d::Zero();     // the last stroke's commanded move
  Eigen::Vector3d stroke_rotation_ = Eigen::Vector3d::Zero();  // and rotation (rotation vector, W)
  bool success_seen_ = false;
  int unfollowed_ = 0;
  bool adapted_ = false;
  bool distrust_ = false;  // an attempt failed while adapted: it never adapts again
  double adapted_time_ = -1.0, gave_up_time_ = -1.0;
  double tremor_amplitude_ = 0.0;
  double tremor_frequency_[kTremorComponents] = {};
  double tremor_phase_[3][kTremorComponents] = {};
  ModeScheduler scheduler_;
};

}  // namespace teleassist::operators
