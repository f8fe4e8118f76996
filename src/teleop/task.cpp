#include "teleassist/teleop/task.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>

namespace teleassist::teleop {

std::string_view TaskName(TaskKind kind) { return kind == TaskKind::kTarget ? "target" : "valve"; }

std::optional<TaskKind> ParseTask(std::string_view name) {
  if (name == "target") return TaskKind::kTarget;
  if (name == "valve") return TaskKind::kValve;
  return std::nullopt;
}

namespace {

// the hinge turns about −z of the valve's axis frame, through its origin
FrameJoint ValveHinge(const core::Pose& X_valve) {
  FrameJoint joint;
  joint.revolute = true;
  joint.point = X_valve.p;
  joint.axis = -(core::QuatToRotation(X_valve.q).col(2));
  return joint;
}

}  // namespace

core::Pose RotateAbout(const FrameJoint& joint, const core::Pose& X, double delta) {
  const Eigen::AngleAxisd rotation(delta, joint.axis);
  core::Pose out;
  out.p = joint.point + rotation * (X.p - joint.point);
  out.q = core::QuatMultiply(core::FromEigen(Eigen::Quaterniond(rotation)), X.q);
  return out;
}

double AngleAbout(const FrameJoint& joint, const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  const auto in_plane = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d r = p - joint.point;
    return Eigen::Vector3d(r - joint.axis.dot(r) * joint.axis);
  };
  const Eigen::Vector3d u = in_plane(from), v = in_plane(to);
  return std::atan2(joint.axis.dot(u.cross(v)), u.dot(v));
}

core::Pose RotateAboutValveAxis(const core::Pose& X_valve, const core::Pose& X,
                                double delta_theta) {
  return RotateAbout(ValveHinge(X_valve), X, delta_theta);
}

double AngleAboutValveAxis(const core::Pose& X_valve, const Eigen::Vector3d& from,
                           const Eigen::Vector3d& to) {
  return AngleAbout(ValveHinge(X_valve), from, to);
}

std::string_view TaskFrameName(TaskFrameId id) {
  switch (id) {
    case TaskFrameId::kTarget:
      return "target";
    case TaskFrameId::kHandleInitial:
      return "handle_initial";
    case TaskFrameId::kHandle:
      return "handle";
    case TaskFrameId::kOpen:
      return "open";
  }
  return "unknown";
}

std::optional<TaskFrameId> FindTaskFrame(TaskKind kind, std::string_view name) {
  if (kind == TaskKind::kTarget) {
    if (name == "target") return TaskFrameId::kTarget;
    return std::nullopt;
  }
  for (const TaskFrameId id :
       {TaskFrameId::kHandleInitial, TaskFrameId::kHandle, TaskFrameId::kOpen}) {
    if (name == TaskFrameName(id)) return id;
  }
  return std::nullopt;
}

std::string TaskFrameNames(TaskKind kind) {
  return kind == TaskKind::kTarget ? "target" : "handle_initial, handle, open";
}

bool TaskFrameMoves(TaskFrameId id) { return id == TaskFrameId::kHandle; }

std::vector<TaskFrameId> DefaultTaskFrames(TaskKind kind, int num_frames) {
  if (kind == TaskKind::kTarget && num_frames == 1) return {TaskFrameId::kTarget};
  if (kind == TaskKind::kValve && num_frames == 2) {
    return {TaskFrameId::kHandleInitial, TaskFrameId::kOpen};
  }
  return {};
}

core::Pose TaskFramePose(TaskFrameId id, const TaskObjects& objects, double initial_angle,
                         double open_angle) {
  switch (id) {
    case TaskFrameId::kTarget:
      return objects.X_target;
    case TaskFrameId::kHandleInitial:
      return RotateAboutValveAxis(objects.X_valve, objects.X_handle,
                                  initial_angle - objects.valve_angle);
    case TaskFrameId::kHandle:
      return objects.X_handle;
    case TaskFrameId::kOpen:
      return RotateAboutValveAxis(objects.X_valve, objects.X_handle,
                                  open_angle - objects.valve_angle);
  }
  return objects.X_target;
}

FrameJoint TaskFrameJoint(TaskFrameId id, const TaskObjects& objects) {
  if (id == TaskFrameId::kHandle) return ValveHinge(objects.X_valve);
  return FrameJoint{};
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
  (*frames)[0] = TaskFramePose(TaskFrameId::kHandleInitial, objects, initial_angle, open_angle);
  (*frames)[1] = TaskFramePose(TaskFrameId::kOpen, objects, initial_angle, open_angle);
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
