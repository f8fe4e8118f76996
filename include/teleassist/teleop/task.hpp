#pragma once
/// @file
/// The two tasks of the paper and what every stage needs to know about them, in plain geometry
/// (no MuJoCo): the valve's arc, the task frames a model is adapted to, perception errors, and the
/// success test.
///
/// Valve (scenes/workcell.xml): the hinge turns the handle about the axis −z of the valve axis
/// frame X_valve, so a handle pose at angle θ becomes the pose at θ + Δθ by the rotation R_{−z}(Δθ)
/// about the axis line through X_valve's origin. θ = 0 is open.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "teleassist/core/quaternion.hpp"
#include "teleassist/teleop/packets.hpp"

namespace teleassist::teleop {

enum class TaskKind : int {
  kTarget = 0,  ///< bring the screwdriver tip onto the target (one task frame: the target)
  kValve = 1,   ///< grasp the handle and turn the valve open (two frames: handle at θ0 and open)
};
std::string_view TaskName(TaskKind kind);  ///< "target", "valve"
std::optional<TaskKind> ParseTask(std::string_view name);

/// The pose `X` (W) carried along the valve's rotation by Δθ (rad): rotated by R_{−z}(Δθ) of the
/// axis frame about the axis line. Used for the handle at another angle and for the hand on the
/// arc.
core::Pose RotateAboutValveAxis(const core::Pose& X_valve, const core::Pose& X, double delta_theta);
/// The signed angle (rad) that carries point `from` onto the half-plane of point `to` about the
/// valve's axis line, in RotateAboutValveAxis()'s sense (both projected onto the wheel's plane),
/// in (−π, π].
double AngleAboutValveAxis(const core::Pose& X_valve, const Eigen::Vector3d& from,
                           const Eigen::Vector3d& to);

/// What an operator believes differently from the truth (configured per trial).
struct PerceptionError {
  double valve_angle_rad = 0.0;                               ///< perceived θ = true θ + this
  Eigen::Vector3d target_position = Eigen::Vector3d::Zero();  ///< added to the target position (m)
  Eigen::Vector3d target_rotation =
      Eigen::Vector3d::Zero();  ///< rotation vector (rad, W) applied
                                ///< on the left of the target orientation
  bool any() const;
};

/// The objects as an operator with `error` perceives `truth`: the valve angle and handle rotated by
/// error.valve_angle_rad about the axis, the target moved and turned.
TaskObjects Perceive(const TaskObjects& truth, const PerceptionError& error);

/// The task frames (global poses) a model of this task is adapted to (paper Sec. II-B):
/// target — {X_target}; valve — {handle at θ0, handle at the open angle θ_open}, like the real
/// recordings (frames.csv: frame 1 the initial configuration, frame 2 the open one).
/// `objects` gives the current valve state; θ0 is the angle at the start of the trial.
std::vector<core::Pose> TaskFrames(TaskKind kind, const TaskObjects& objects, double initial_angle,
                                   double open_angle);
/// Same into `frames` (resized to the frame count: no allocation once it has the capacity).
void TaskFrames(TaskKind kind, const TaskObjects& objects, double initial_angle, double open_angle,
                std::vector<core::Pose>* frames);

/// The named task frames a task offers, that a model's frames are adapted to (TpHsmm::frames):
/// target — `target` (the target site); valve — `handle_initial` (the handle at θ0, static, the
/// paper's frame 1), `handle` (the handle where it is now: it turns with the valve, a moving
/// frame) and `open` (the handle at the open angle, static, the paper's frame 2).
enum class TaskFrameId : int { kTarget = 0, kHandleInitial = 1, kHandle = 2, kOpen = 3 };
std::string_view TaskFrameName(TaskFrameId id);
/// The frame of that name among the task's frames; nothing for a name the task does not have.
std::optional<TaskFrameId> FindTaskFrame(TaskKind kind, std::string_view name);
/// The names of the task's frames, in the order above ("target"; "handle_initial, handle, open").
std::string TaskFrameNames(TaskKind kind);
/// True for a frame that moves during the task (the valve's `handle`).
bool TaskFrameMoves(TaskFrameId id);
/// The frames a model file without names (format 1) is taken to have: the paper's (target:
/// {target}; valve: {handle_initial, open}), or nothing when P does not fit them.
std::vector<TaskFrameId> DefaultTaskFrames(TaskKind kind, int num_frames);
/// Pose of a named frame (W) given the sensed objects, the initial and the open valve angle.
core::Pose TaskFramePose(TaskFrameId id, const TaskObjects& objects, double initial_angle,
                         double open_angle);

/// How a moving task frame moves: about an axis line fixed in W (a revolute joint, the valve's
/// hinge), so that a pose held in the frame moves on a circle about that line. Angles follow
/// RotateAboutValveAxis()'s sense for the valve.
struct FrameJoint {
  bool revolute = false;                            ///< false: the frame does not move
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  ///< a point on the axis (W)
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< unit direction of the axis (W)
};
/// The joint a frame moves by (the valve's hinge for `handle`; none for the others).
FrameJoint TaskFrameJoint(TaskFrameId id, const TaskObjects& objects);
/// The pose X carried by angle δ (rad) about the joint's axis line.
core::Pose RotateAbout(const FrameJoint& joint, const core::Pose& X, double delta);
/// The signed angle (rad) about the joint that carries point `from` onto the half-plane of point
/// `to` (both projected onto the plane normal to the axis), in (−π, π].
double AngleAbout(const FrameJoint& joint, const Eigen::Vector3d& from, const Eigen::Vector3d& to);

/// Success criteria (configured per trial).
struct SuccessCriteria {
  double position_tolerance_m = 0.01;  ///< target: tool tip within this of the target site
  double axis_tolerance_rad =
      0.2617993877991494;       ///< target: angle between tool z and target z (15°)
  double open_angle_rad = 0.0;  ///< valve: success once θ <= this (+ tolerance)
  double angle_tolerance_rad = 0.08726646259971647;  ///< valve: 5°
};

/// True when the task is done: target — |p_tip − p_target| <= tol and ∠(z_tip, z_target) <= tol;
/// valve — θ <= open_angle + angle_tolerance.
bool TaskSucceeded(TaskKind kind, const core::Pose& X_tool, const TaskObjects& objects,
                   const SuccessCriteria& criteria);

}  // namespace teleassist::teleop
