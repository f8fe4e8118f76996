#pragma once
/// @file
/// Where a recording's valve was: the initial valve angle of a trial from a recorded task frame.
/// The real recordings (data/baxter_valve/frames.csv) give frame 1 as the pose of the hand where it
/// grasped the handle; a trial at the recordings' placement (`task.valve.position: [0.59, −1.145,
/// 0.26]`, the stage's own) starts its valve at the angle that puts the handle there.

#include <Eigen/Core>

#include "teleassist/robot/workcell.hpp"

namespace teleassist::experiments {

/// The hinge angle (rad, in (−π, π]) at which the handle site `valve_handle` of the workcell that
/// `compose` describes lies in the half-plane of point `p` about the valve's hinge axis (both
/// projected on the wheel's plane): the valve angle whose handle points at p. compose.workcell's
/// own valve_angle is ignored. Composes and compiles the workcell once (MuJoCo).
/// @throws what robot::ComposeWorkcell and the model load throw; core::FileFormatError naming the
///   stage when p lies on the axis (no direction).
double ValveAngleToward(const robot::ComposeOptions& compose, const Eigen::Vector3d& p);

}  // namespace teleassist::experiments
