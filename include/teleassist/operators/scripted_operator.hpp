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
/// Move and wait: every stroke is a minimum-jerk path of duration max(min_move_s,
/// distance / speed, angle / angular_speed) (× a seeded speed factor). When it ends the operator
/// waits until the feedback it holds was sent at least settle_s after the stroke ended (it sees the
/// result: about one round trip), then compares, in its perceived frames, where the remote
/// end-effector is with where it should be; beyond tolerance_m it makes a corrective stroke
/// (commanded pose shifted by the perceived error), at most max_corrections times.
/// A grasp that the feedback does not show within grasp_timeout_s after it should (the hand missed
/// the handle), or a target stroke after which the feedback shows no success, makes the operator
/// re-estimate: its perception error shrinks by relearn_factor (the person looks again at the
/// delayed view), it opens the gripper and goes back to approach. So delay costs time as it does
/// for people, and a wrong belief is corrected from the delayed view or the trial runs out of time.
///
/// Human imprecision, seeded: end-point scatter (Gaussian, per stroke end), tremor (band-limited
/// noise: a sum of sinusoids around tremor_frequency_hz with seeded phases, RMS tremor_rms_m),
/// speed variation (stroke duration × exp(N(0, speed_variation²))).

#include <random>
#include <vector>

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
  double speed_m_s = 0.15;             ///< mean hand speed of a stroke
  double angular_speed_rad_s = 0.8;    ///< mean hand rotation speed of a stroke
  double min_move_s = 0.6;             ///< shortest stroke
  double turn_speed_rad_s = 0.5;       ///< valve turning speed (rad of valve angle per second)
  double approach_distance_m = 0.08;   ///< approach pose offset along the grasp / tool axis
  double tolerance_m = 0.008;          ///< perceived error that triggers a correction
  double settle_s = 0.3;               ///< feedback must be this recent past the stroke end
  int max_corrections = 4;             ///< per via-point
  double grasp_timeout_s = 1.0;        ///< wait for the grasp to show, past the round trip
  double relearn_factor = 0.5;         ///< perception error × this after a failed attempt
  double open_angle_rad = 0.0;         ///< valve: the angle the operator turns to
  ImprecisionOptions imprecision;
  std::vector<ModeSwitch> schedule;
};

/// Reads a `scripted:` operator config section (every ScriptedOptions field by its name, perception
/// under `perception: {valve_angle_deg, target_position, target_rotation_deg}`, imprecision under
/// `imprecision:`, mode switches under `schedule: [{time_s: 2.0, mode: sc}, {after: approach, mode:
/// ac}]`). Unknown keys and out-of-range values are ConfigErrors naming file:line:col.
/// `task` comes from the trial, not from this section.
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
  // implementation state (the implementer may change the private part freely)
  ScriptedOptions options_;
  teleop::PerceptionError perception_;
  std::mt19937_64 rng_;
  int failed_attempts_ = 0;
  int corrections_ = 0;
  // the rest of the state machine (fixed-size members only: no allocation in Step)
};

}  // namespace teleassist::operators
