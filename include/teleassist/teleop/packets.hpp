#pragma once
/// @file
/// What crosses the delay line in each direction, and the assistance modes an uplink packet may
/// request: the vocabulary shared by the operators, the delay line, the assistance engine and the
/// trial runner. Fixed-size types only, so a delay line holds them without allocating.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "teleassist/core/quaternion.hpp"

namespace teleassist::teleop {

using Vector6d = Eigen::Matrix<double, 6, 1>;

/// The four assistance modes of the paper (Sec. II-D, III).
enum class Mode : int {
  kDirect = 0,          ///< DC: the operator's pose passes through
  kShared = 1,          ///< SC: GMR + product of Gaussians, LQR with precision Σ̂⁻¹
  kAutonomous = 2,      ///< AC: HSMM forward variable + finite-horizon LQT
  kVirtualFixture = 3,  ///< VFC: phase variable driven by the operator
};
inline constexpr int kNumModes = 4;

/// "dc", "sc", "ac", "vfc".
std::string_view ModeName(Mode mode);
/// Inverse of ModeName (also accepts "direct", "shared", "autonomous", "virtual_fixture").
std::optional<Mode> ParseMode(std::string_view name);

/// The modes a remote side offers, by name, in the order of their index in an uplink mode request:
/// the assistance engine's registry (assist::PolicyModeNames(), assist::Policies()), whose first
/// four are Mode's. The operators do not link the engine; whoever builds them passes its list.
using ModeNames = std::vector<std::string>;
/// The paper's four, {"dc", "sc", "ac", "vfc"} (Mode order): for operators built without an engine.
const ModeNames& PaperModeNames();
/// Index of `name` in `modes`; the paper's long names ("direct", ..., ParseMode) stand for their
/// short ones. −1 when `modes` has no such mode.
int FindMode(const ModeNames& modes, std::string_view name);
/// "dc, sc, ac, vfc, ..." for messages.
std::string ModeList(const ModeNames& modes);

/// Operator side → remote side. All poses in the world frame W (the robot base frame).
struct UplinkPacket {
  double send_time = 0.0;  ///< simulation time at which the operator side sent it (s)
  /// The operator's command: the master hand pose mapped into the remote workspace by the clutch
  /// map, i.e. where the operator wants the remote end-effector frame.
  core::Pose X_cmd;
  Vector6d V_cmd = Vector6d::Zero();  ///< its twist [v; ω] (m/s, rad/s)
  bool gripper_closed = false;        ///< gripper command
  /// A mode switch requested by the operator with this packet (-1: none): the mode's index in the
  /// remote side's ModeNames (the engine's registry; int(Mode) for the paper's four). The engine
  /// refuses, with an event, an index it has no runnable mode for.
  int mode_request = -1;
};

/// The task objects as the remote side senses them (true poses; the operator may misperceive them).
struct TaskObjects {
  double valve_angle = 0.0;  ///< hinge angle θ (rad): 0 = open, π/2 = handle below the axis
  core::Pose X_valve;        ///< valve axis frame `valve_base`: origin on the axis, z along it
  core::Pose X_handle;       ///< grasp site `valve_handle` (turns with the valve)
  core::Pose X_target;       ///< screwdriver target site `target_site` (z: the tool's approach)
  /// The remote gripper holds the object (the valve handle): what the remote side senses of its
  /// own grasp (the weld in the simulation; finger position and force on a real gripper).
  bool held = false;
};

/// Remote side → operator side.
struct DownlinkPacket {
  double send_time = 0.0;  ///< simulation time at which the remote side sent it (s)
  core::Pose X_ee;         ///< remote end-effector frame (the grasp point or the tool tip)
  Vector6d V_ee = Vector6d::Zero();  ///< its twist
  bool gripper_closed = false;       ///< gripper state
  bool grasped = false;              ///< the grasp weld holds the valve handle
  /// The task looks done in the remote scene (what a person sees on the video: the screwdriver on
  /// the screw, the valve open); the operator still only sees it one delay later.
  bool success = false;
  TaskObjects objects;
  int mode = 0;  ///< the mode the remote side is in (its registry index, as mode_request)
};

}  // namespace teleassist::teleop
