#pragma once
/// @file
/// The operator: whoever drives the master arm. It sees the remote scene only through the downlink
/// (delayed) and feels its own hand directly; it outputs where it wants the remote end-effector,
/// which the runner maps into a master-hand target through the inverse clutch map, so the master
/// arm (with its real inertia and lag, through control::ImpedanceDrive) carries the command.
/// Implementations: ScriptedOperator (a model of a person doing the task), RecordedOperator (a
/// replayed CSV of hand poses); a live person later. Per-tick contract: Step() neither throws nor
/// allocates.

#include <string>
#include <vector>

#include "teleassist/core/quaternion.hpp"
#include "teleassist/core/status.hpp"
#include "teleassist/delay/delay_line.hpp"
#include "teleassist/teleop/packets.hpp"

namespace teleassist::core {
class ConfigNode;
}

namespace teleassist::operators {

struct OperatorInput {
  double time = 0.0;  ///< simulation time (s)
  /// The newest downlink packet the operator has (feedback.has_packet is false until the first one
  /// arrives). @pre not null.
  const delay::Received<teleop::DownlinkPacket>* feedback = nullptr;
  /// The operator's own hand (the master end-effector through the clutch map), felt without delay.
  core::Pose X_hand;
};

struct OperatorOutput {
  core::Pose X_cmd;                                   ///< desired remote end-effector pose (W)
  teleop::Vector6d V_cmd = teleop::Vector6d::Zero();  ///< its twist [v; ω]
  bool gripper_closed = false;
  int mode_request =
      -1;             ///< a mode switch requested this tick (its teleop::ModeNames index), else -1
  bool done = false;  ///< the task looks done to the operator (it has stopped acting)
  /// It has given up: the feedback shows the task not done and it has no retries left (a failed
  /// state, ScriptedOptions::failed_state). It has stopped acting; the trial ends.
  bool gave_up = false;
  /// It has noticed the assistance at work and stopped correcting (ScriptedOptions::adaptation).
  bool adapted = false;
  int phase = 0;  ///< index of the current phase (PhaseName() for its name)
};

/// A scheduled mode switch: at `time_s` (when >= 0), or after phase `after_phase` (when not
/// empty): when the operator completes that phase and moves on to the next one ("after the
/// approach"), request `mode`. Each fires once (a phase repeated after a failed attempt does not
/// fire it again); at most one switch per tick, in schedule order, a later one on the next tick.
struct ModeSwitch {
  double time_s = -1.0;
  std::string after_phase;
  int mode = 0;  ///< the mode's index in the teleop::ModeNames the schedule was parsed with
};

/// Reads a `schedule:` sequence `[{time_s: 2.0, mode: sc}, {after: approach, mode: ac}]`: each
/// element has `mode` (a name of `modes`, teleop::FindMode) and exactly one of `time_s` (>= 0) and
/// `after` (one of `phases`; an empty list refuses `after`). An absent or null node is an empty
/// schedule. @throws core::ConfigError naming file:line:col and the key.
std::vector<ModeSwitch> ParseModeSchedule(const core::ConfigNode& node,
                                          const std::vector<std::string>& phases,
                                          const teleop::ModeNames& modes);

class Operator {
 public:
  virtual ~Operator() = default;
  /// One control tick. No allocation, no throw.
  virtual core::Status Step(const OperatorInput& input, OperatorOutput* output) = 0;
  /// Name of phase `index` ("approach", "reach", ...; "replay" for a recording). Static storage.
  virtual const char* PhaseName(int index) const = 0;
  virtual int NumPhases() const = 0;
};

}  // namespace teleassist::operators
