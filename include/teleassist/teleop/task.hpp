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
