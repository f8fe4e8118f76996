#include "teleassist/teleop/task.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace teleassist::teleop {

std::string_view TaskName(TaskKind kind) { return kind == TaskKind::kTarget ? "target" : "valve"; }

std::optional<TaskKind> ParseTask(std::string_view name) {
  if (name == "target") return TaskKind::kTarget;
  if (name == "valve") return TaskKind::kValve;
  return std::nullopt;
}

core::Pose RotateAboutValveAxis(const core::Pose& X_valve, const core::Pose& X,
                                double delta_theta) {
  // the hinge turns about −z of the axis frame, through its origin
  const Eigen::Vector3d axis = -(core::QuatToRotation(X_valve.q).col(2));
  const Eigen::AngleAxisd rotation(delta_theta, axis);
  core::Pose out;
  out.p = X_valve.p + rotation * (X.p - X_valve.p);
  out.q = core::QuatMultiply(core::FromEigen(Eigen::Quaterniond(rotation)), X.q);
  return out;
}

double AngleAboutValveAxis(const core::Pose& X_valve, const Eigen::Vector3d& from,
                           const Eigen::Vector3d& to) {
  const Eigen::Vector3d axis = -(core::QuatToRotation(X_valve.q).col(2));
  const auto in_plane = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d r = p - X_valve.p;
    return Eigen::Vector3d(r - axis.dot(r) * axis);
  };
  const Eigen::Vector3d u = in_plane(from), v = in_plane(to);
  return std::atan2(axis.dot(u.cross(v)), u.dot(v));
}

bool PerceptionError::any() const {
  return valve_angle_rad != 0.0 || !target_position.isZero(0.0) || !target_rotation.isZero(0.0);
}

TaskObjects Perceive(const TaskObjects& truth, const PerceptionError& error) {
  TaskObjects out = truth;
  out.valve_angle = truth.valve_angle + error.valve_angle_rad;
  out.X_handle = RotateAboutValveAxis(truth.X_valve, truth.X_handle, error.valve_angle_rad);
  out.X_target.p = truth.X_target.p + error.target_position;
  out.X_target.q = core::QuatMultiply(core::QuatExp(error.target_rotation), truth.X_target.q);
  return out;
}

std::vector<core::Pose> TaskFrames(TaskKind kind, const TaskObjects& objects, double initial_angle,
                                   double open_angle) {
  std::vector<core::Pose> frames;
  TaskFrames(kind, objects, initial_angle, open_angle, &frames);
  return frames;
}

void TaskFrames(TaskKind kind, const TaskObjects& objects, double initial_angle, double open_angle,
                std::vector<core::Pose>* frames) {
  if (kind == TaskKind::kTarget) {
    frames->resize(1);
    (*frames)[0] = objects.X_target;
    return;
  }
  frames->resize(2);
  (*frames)[0] =
      RotateAboutValveAxis(objects.X_valve, objects.X_handle, initial_angle - objects.valve_angle);
  (*frames)[1] =
      RotateAboutValveAxis(objects.X_valve, objects.X_handle, open_angle - objects.valve_angle);
}

bool TaskSucceeded(TaskKind kind, const core::Pose& X_tool, const TaskObjects& objects,
                   const SuccessCriteria& criteria) {
  if (kind == TaskKind::kValve) {
    return objects.valve_angle <= criteria.open_angle_rad + criteria.angle_tolerance_rad;
  }
  const double distance = (X_tool.p - objects.X_target.p).norm();
  const Eigen::Vector3d z_tool = core::QuatToRotation(X_tool.q).col(2);
  const Eigen::Vector3d z_target = core::QuatToRotation(objects.X_target.q).col(2);
  const double angle = std::acos(std::clamp(z_tool.dot(z_target), -1.0, 1.0));
  return distance <= criteria.position_tolerance_m && angle <= criteria.axis_tolerance_rad;
}

}  // namespace teleassist::teleop
