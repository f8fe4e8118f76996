#pragma once
/// @file
/// The operator when a person drives the master arm (teleassist-live): the window's input moves a
/// hand target (LiveCommand), and each control tick the operator's command steps toward it at a
/// bounded speed; gripper and mode requests go into the uplink packet as the scripted operator's
/// do. Every tick's output is recorded (preallocated in Reset) and written as a recorded-operator
/// CSV (the demonstration format plus gripper and mode columns), which `operator: recorded` with
/// `interpolation: hold` replays bit for bit: the command's quaternion is a fixed point of the
/// reader's normalisation, its twist is zero, and the first tick requests the initial mode as the
/// recorded operator's first sample does.

#include <filesystem>
#include <vector>

#include "teleassist/operators/operator.hpp"

namespace teleassist::live {

/// What the person asks for now (written by the window between ticks).
struct LiveCommand {
  core::Pose X_target;  ///< desired remote end-effector pose (W)
  bool gripper_closed = false;
  int mode = 0;  ///< the requested mode's registry index (assist::Policies(), uplink index)
};

struct LiveOperatorOptions {
  double max_speed_m_s = 0.4;            ///< the command's largest linear speed toward the target
  double max_angular_speed_rad_s = 1.5;  ///< and angular speed
  double control_dt = 1e-3;              ///< the control tick (s)
  double capacity_s = 600.0;             ///< the recording holds this much time (then stops)
};

/// One recorded control tick.
struct LiveSample {
  double t;
  core::Pose X;
  bool gripper;
  int mode;
};

class LiveOperator final : public operators::Operator {
 public:
  /// @throws std::invalid_argument on non-positive speeds, control_dt or capacity.
  void Reset(const LiveOperatorOptions& options, const core::Pose& X_start, int initial_mode);
  core::Status Step(const operators::OperatorInput& input,
                    operators::OperatorOutput* output) override;
  const char* PhaseName(int index) const override { return index == 0 ? "live" : "unknown"; }
  int NumPhases() const override { return 1; }

  LiveCommand* command() { return &command_; }
  const LiveCommand& command() const { return command_; }
  const core::Pose& X_start() const { return X_start_; }
  const std::vector<LiveSample>& samples() const { return samples_; }
  /// operator.csv: t,x,y,z,qw,qx,qy,qz,gripper,mode, one row per control tick, full precision.
  /// @throws core::IoError.
  void WriteRecording(const std::filesystem::path& file) const;

 private:
  LiveOperatorOptions options_;
  LiveCommand command_;
  core::Pose X_start_, X_cmd_;
  int last_mode_ = -1;
  bool reset_ = false;
  std::vector<LiveSample> samples_;
};

/// q / ‖q‖ repeated until it no longer changes (at most a few times): a quaternion the recording
/// reader's normalisation leaves bit for bit as it is.
core::Quat4 StableNormalized(const core::Quat4& q);

}  // namespace teleassist::live
