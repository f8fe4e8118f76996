#pragma once
/// @file
/// Replays a recording of timestamped hand poses: the demonstration format (docs/FORMATS.md:
/// t,x,y,z,qw,qx,qy,qz, optional dx..dqz which are ignored), so the real Baxter recordings in
/// data/baxter_valve replay as they are, plus optional columns `gripper` (0 open, 1
/// closed) and `mode` (a mode's index in the remote side's teleop::ModeNames, the assistance
/// registry's order: 0 dc, 1 sc, 2 ac, 3 vfc, then the other registered modes; a switch when it
/// changes; the trial refuses an index that names no registered mode). The poses are remote
/// end-effector poses in W; the runner drives the master arm through the inverse clutch map.
///
/// Between samples positions are interpolated linearly and orientations by slerp (shorter way);
/// the twist is that of the interpolant (constant per segment). Before the first sample the command
/// holds the first pose, after the last it holds the last and the operator is done. The gripper
/// and mode columns are sample-and-hold (the value of the last sample at or before t).

#include <filesystem>
#include <string>
#include <vector>

#include "teleassist/operators/gripper_derivation.hpp"
#include "teleassist/operators/mode_scheduler.hpp"
#include "teleassist/operators/operator.hpp"

namespace teleassist::core {
class ConfigNode;
}

namespace teleassist::operators {

/// A recording in memory (validated).
struct Recording {
  std::string source;            ///< file name, for messages
  std::vector<double> t;         ///< strictly increasing (s)
  std::vector<core::Pose> pose;  ///< unit quaternions, each in the hemisphere of the previous
  std::vector<bool> gripper;     ///< empty when the file has no gripper column
  std::vector<int> mode;         ///< empty when the file has no mode column
};

/// Largest accepted |‖q‖ − 1| of a recorded quaternion (the real recordings are unit to ~1e-9;
/// anything further off is a broken file, not rounding). Accepted quaternions are normalised.
inline constexpr double kRecordingQuatNormTolerance = 1e-2;

/// Reads a recording. @throws core::MissingInputError; core::FileFormatError naming file:line on a
/// missing column, a non-number, non-increasing times, a quaternion far from unit norm
/// (|‖q‖ − 1| > 1e-2), a gripper value other than 0/1, a mode that is not an index (an integer
/// >= 0; CheckRecordingModes checks it against the modes offered), fewer than 2 samples.
Recording ReadRecording(const std::filesystem::path& path);
Recording ParseRecording(const std::string& text, const std::string& file);
/// @throws core::FileFormatError naming the recording, the sample and its time when its mode
///   column requests an index `modes` does not have.
void CheckRecordingModes(const Recording& recording, const teleop::ModeNames& modes);

struct RecordedOptions {
  std::filesystem::path file;  ///< the recording
  /// Recording time played at trial time t: t_rec = t_first + time_scale·(t − start_s), where
  /// t_first is the first sample's time. start_s > 0 holds the first pose for that long.
  double start_s = 0.0;
  double time_scale = 1.0;  ///< > 0; 0.5 plays at half speed
  /// false (`interpolation: linear`): linear/slerp between samples, the interpolant's twist.
  /// true (`interpolation: hold`): the pose of the last sample at or before t_rec and a zero twist,
  /// so a recording taken at the control rate (teleassist-live's operator.csv) replays its commands
  /// bit for bit.
  bool hold = false;
  std::vector<ModeSwitch> schedule;  ///< time-based switches (after_phase is not allowed here)
  /// `gripper: derive`: a recording without a gripper column gets one from its path
  /// (gripper_derivation.hpp), with the handle and the open pose of demonstration `demo` in
  /// `frames`; a gripper column in the file wins. `gripper: column` (default): the file's column,
  /// open throughout without one.
  bool derive_gripper = false;
  std::filesystem::path frames;  ///< empty: frames.csv beside `file`
  int demo = 0;                  ///< 0: N of the file's name demo_N.csv
  GripperDerivation derivation;
  /// `posture: path`: the trial starts both arms in the posture this path implies and moves the
  /// remote tracker's null-space posture along it (experiments/start_pose.hpp); `posture:
  /// config` (default): control.remote_q0, master_q0 and remote_posture.
  bool posture_from_path = false;
};

/// The recording `options` names, with its gripper derived when `derive_gripper` is set and the
/// file has no gripper column (the derived grasp into *grip when given; close_index −1 otherwise).
/// @throws what ReadRecording, ReadRecordingFrames and DeriveGripper throw; core::FileFormatError
///   naming the file when the demonstration index cannot be told (no `demo`, and a name other
///   than demo_N.csv).
Recording LoadRecording(const RecordedOptions& options, DerivedGrip* grip = nullptr);

/// Reads a `recorded:` operator config section {file, start_s, time_scale, interpolation (linear or
/// hold), schedule, gripper (column or derive), frames, demo, dwell {speed_m_s, time_s,
/// distance_m}, posture (config or path)}; a relative `file` or `frames` is resolved against the
/// config file's folder. ConfigErrors as usual. A schedule's modes are names of `modes`.
RecordedOptions ParseRecordedOptions(const core::ConfigNode& node,
                                     const teleop::ModeNames& modes = teleop::PaperModeNames());

class RecordedOperator final : public Operator {
 public:
  /// @throws std::invalid_argument on bad options or an empty recording.
  void Reset(const Recording& recording, const RecordedOptions& options);
  core::Status Step(const OperatorInput& input, OperatorOutput* output) override;
  const char* PhaseName(int index) const override;  ///< 0 "hold", 1 "replay", 2 "done"
  int NumPhases() const override { return 3; }

  /// The interpolated pose at recording time t_rec (for tests and for metrics against the path);
  /// the first pose before the first sample, the last after the last.
  core::Pose PoseAt(double t_rec) const;
  /// Same, with the interpolant's twist per unit recording time (×time_scale for trial time).
  void EvaluateAt(double t_rec, core::Pose* X, teleop::Vector6d* V) const;
  double duration_s() const;  ///< trial time at which the replay ends
  const Recording& recording() const { return recording_; }

 private:
  /// Index i of the last sample with t[i] <= t_rec (0 before the first sample).
  int SampleAtOrBefore(double t_rec) const;

  Recording recording_;
  RecordedOptions options_;
  ModeScheduler scheduler_;
  int last_mode_ = -1;  // the recording's mode last requested (-1: none yet)
  bool reset_ = false;
};

}  // namespace teleassist::operators
