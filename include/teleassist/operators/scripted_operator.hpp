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

struct ScriptedOptions {
  teleop::TaskKind task = teleop::TaskKind::kValve;
  teleop::PerceptionError perception;  ///< what the operator believes wrongly
  double speed_m_s = 0.12;             ///< mean hand speed of a stroke
  double angular_speed_rad_s = 0.8;    ///< mean hand rotation speed of a stroke
  double min_move_s = 1.0;             ///< shortest stroke (a precise docking move)
  double turn_speed_rad_s = 0.5;       ///< valve turning speed (rad of valve angle per second)
  double approach_distance_m = 0.08;   ///< approach pose offset along the grasp / tool axis
  double tolerance_m = 0.008;          ///< perceived error that triggers a correction
  double tolerance_rad = 0.05;         ///< same in orientation, and in valve angle after a turn
  double reaction_s = 0.3;             ///< from the first view of the scene to the first stroke
  double settle_s = 0.3;               ///< feedback must be this recent past the stroke end
  int max_corrections = 4;             ///< per via-point
  double grasp_timeout_s = 1.0;        ///< wait for the grasp to show, past the round trip
  double relearn_factor = 0.5;         ///< perception error × this after a failed attempt
  double open_angle_rad = 0.0;         ///< valve: the angle the operator turns to (from the trial)
  ImprecisionOptions imprecision;
  std::vector<ModeSwitch> schedule;
};

/// @throws std::invalid_argument naming the field when an option is out of range (the ranges the
/// parser enforces: speeds, turn speed and tolerances > 0; times, distances, scatter, tremor and
/// speed variation >= 0; max_corrections >= 0; relearn_factor in [0, 1]; tremor frequency > 0).
void ValidateScriptedOptions(const ScriptedOptions& options);

/// Phase names of a task, in order: target — approach, insert, done; valve — approach, reach,
/// grasp, turn, release, retreat, done.
std::vector<std::string> ScriptedPhaseNames(teleop::TaskKind task);

/// Reads a `scripted:` operator config section (every ScriptedOptions field by its name, perception
/// under `perception: {valve_angle_deg, target_position, target_rotation_deg}`, imprecision under
/// `imprecision:`, mode switches under `schedule: [{time_s: 2.0, mode: sc}, {after: approach, mode:
/// ac}]`, `after` naming a phase of `task`). Every key optional; unknown keys and out-of-range
/// values are ConfigErrors naming file:line:col. `task` and `open_angle_rad` come from the trial,
/// not from this section.
ScriptedOptions ParseScriptedOptions(const core::ConfigNode& node, teleop::TaskKind task);

class ScriptedOperator final : public Operator {
 public:
  /// Preallocates; starts in the first phase with the command at `X_start` (the remote end-effector
  /// pose at t = 0, which the operator sees on the first frame). @throws std::invalid_argument on a
  /// bad option.
  void Reset(const ScriptedOptions& options, const core::Pose& X_start, std::uint64_t seed);
  core::Status Step(const OperatorInput& input, OperatorOutput* output) override;
  const char* PhaseName(int index) const override;
  int NumPhases() const override;

  /// Number of failed attempts (grasps that did not hold, target strokes without success).
  int failed_attempts() const { return failed_attempts_; }
  /// Corrective strokes made so far.
  int corrections() const { return corrections_; }
  /// The perception error the operator holds now (shrinks after failed attempts).
  const teleop::PerceptionError& perception() const { return perception_; }

 private:
  enum class Stage { kWaitView, kReact, kMove, kSettle, kGrip, kRelease, kDone };
  static constexpr int kTremorComponents = 3;

  /// The command (without tremor) at t: the current stroke or arc.
  core::Pose Plan(double t) const;
  /// The via-point of the current phase in the perceived frames.
  core::Pose Goal(double t) const;
  /// Valve: the grasp orientation on the perceived handle (hand z along the axis), `flipped`: that
  /// turned by π about the hand axis (the other grip of the knob).
  core::Quat4 Grip(bool flipped) const;
  /// Valve: the perceived turn still to make, open angle − perceived angle (rad).
  double TurnAngle() const;
  /// Valve: whether to take the flipped grip (end-state comfort: the grip nearer the rest
  /// orientation at the end of the turn).
  bool ChooseFlippedGrip() const;
  /// Stroke from the current command to `goal` (+ scatter), starting at t.
  void StartStroke(const core::Pose& goal, double t);
  void BeginPhase(double t);
  void Advance(double t);
  void FailAttempt(double t);
  void Relearn();
  void Evaluate(double t, const teleop::DownlinkPacket& seen);
  bool FeedbackShows(const delay::Received<teleop::DownlinkPacket>& fb, double since) const;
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
  double tremor_amplitude_ = 0.0;
  double tremor_frequency_[kTremorComponents] = {};
  double tremor_phase_[3][kTremorComponents] = {};
  ModeScheduler scheduler_;
};

}  // namespace teleassist::operators
