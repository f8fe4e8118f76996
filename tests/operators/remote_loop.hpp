#pragma once
/// @file
/// A small closed loop for testing operators without a simulator: a "perfect remote" whose
/// end-effector follows the received command exactly (or with a first-order lag), real delay
/// links in both directions, and the task objects in plain geometry (the workcell's valve and
/// target, scenes/workcell.xml). The valve turns only when grasped, by the hand's angle about the
/// axis; the grasp engages when the gripper closes within grasp_tolerance_m of the handle.
/// The links are a fixed-delay FIFO at 100 Hz (FixedDelay below).

#include <Eigen/Geometry>
#include <cmath>
#include <vector>

#include "teleassist/delay/delay_line.hpp"  // delay::Received
#include "teleassist/operators/operator.hpp"
#include "teleassist/teleop/task.hpp"

namespace teleassist::operators::testloop {

/// The workcell's valve axis frame: origin on the axis, z along −y (away from the robot).
inline core::Pose ValveFrame() {
  core::Pose X;
  X.p = Eigen::Vector3d(0.59, -1.145, 0.26);
  X.q = core::Quat4(std::sqrt(0.5), std::sqrt(0.5), 0.0, 0.0);
  return X;
}
inline constexpr double kHandleRadius = 0.175;  ///< m, from the axis
inline constexpr double kHandleDepth = -0.06;   ///< m, along the axis frame's z

/// The grasp site at valve angle θ: R_valve R_z(−θ) applied to (r, 0, depth).
inline core::Pose HandleAt(double theta) {
  const core::Pose V = ValveFrame();
  const Eigen::Quaterniond q_rel(Eigen::AngleAxisd(-theta, Eigen::Vector3d::UnitZ()));
  core::Pose X;
  X.p = V.p + core::QuatToRotation(V.q) * (q_rel * Eigen::Vector3d(kHandleRadius, 0, kHandleDepth));
  X.q = core::QuatMultiply(V.q, core::FromEigen(q_rel));
  return X;
}

/// The screwdriver target: on the table, z pointing down.
inline core::Pose TargetPose() {
  core::Pose X;
  X.p = Eigen::Vector3d(0.72, -0.62, -0.1);
  X.q = core::Quat4(0.0, 1.0, 0.0, 0.0);
  return X;
}

/// The remote end-effector at the start (the hold trial's remote tool tip, z down).
inline core::Pose StartPose() {
  core::Pose X;
  X.p = Eigen::Vector3d(0.687, -0.100, -0.035);
  X.q = core::Quat4(0.0, 1.0, 0.0, 0.0);
  return X;
}

struct LoopOptions {
  teleop::TaskKind task = teleop::TaskKind::kValve;
  double delay_s = 0.0;    ///< one-way, both directions
  double lag_tau_s = 0.0;  ///< remote first-order lag (0: follows exactly)
  double dt = 1e-3;        ///< tick (s)
  double time_limit_s = 90.0;
  double grasp_tolerance_m = 0.02;
  double initial_angle = M_PI / 2;   ///< valve θ0 (handle below the axis)
  teleop::SuccessCriteria criteria;  ///< open angle 0, 5°; 1 cm, 15°
  bool record_stream = false;
  bool stop_when_done = true;  ///< end the loop once the operator reports done (or gave up)
  /// An ideal assistance: the remote places the hand at the command rotated by this about the
  /// valve axis (valve: −the operator's angle error puts its believed handle on the true one) and
  /// then shifted by assist_shift (target: true − believed target).
  double assist_valve_rotation = 0.0;
  Eigen::Vector3d assist_shift = Eigen::Vector3d::Zero();
  bool frozen_remote = false;  ///< the remote ignores every command (stays at the start)
  bool valve_locked = false;   ///< the valve does not turn (a grasp holds, the hand stays)
};

struct Tick {
  double t;
  OperatorOutput out;
};

struct LoopResult {
  bool success = false;
  double completion_time = -1.0;  ///< first success at the remote (s)
  bool done = false;
  double done_time = -1.0;  ///< the operator reported done
  bool gave_up = false;
  double gave_up_time = -1.0;  ///< the operator gave up
  int final_phase = 0;
  double valve_angle = 0.0;
  double tip_error = 0.0;                      ///< |X_ee − target| at the end (target task)
  std::vector<double> grasp_attempt_distance;  ///< |X_ee − handle| at each gripper closing
  std::vector<Tick> stream;                    ///< when record_stream
  std::vector<Tick> mode_requests;             ///< ticks with a mode request
  std::vector<std::pair<double, int>> phase_changes;
};

inline teleop::TaskObjects Objects(double theta) {
  teleop::TaskObjects o;
  o.valve_angle = theta;
  o.X_valve = ValveFrame();
  o.X_handle = HandleAt(theta);
  o.X_target = TargetPose();
  return o;
}

// angle of p about the valve axis in the axis frame's x–y plane
inline double AngleAboutAxis(const Eigen::Vector3d& p) {
  const core::Pose V = ValveFrame();
  const Eigen::Vector3d local = core::QuatToRotation(V.q).transpose() * (p - V.p);
  return std::atan2(local.y(), local.x());
}

/// A fixed-delay FIFO with a send grid: the delay line's timing without jitter or loss (a
/// stand-in for delay::DelayLine with the same calls).
template <class Packet>
class FixedDelay {
 public:
  void Reset(double delay_s, double rate_hz) {
    delay_s_ = delay_s;
    period_ = 1.0 / rate_hz;
    next_ = 0;
    queue_.clear();
    queue_.reserve(static_cast<std::size_t>(std::ceil(delay_s * rate_hz)) + 16);
    head_ = 0;
  }
  bool SendDue(double t) const { return t + 1e-9 >= next_ * period_; }
  void Send(double t, const Packet& p) {
    while (next_ * period_ <= t + 1e-9) ++next_;
    queue_.push_back({t, p});
  }
  void Step(double t, delay::Received<Packet>* out) {
    out->fresh = false;
    while (head_ < queue_.size() && queue_[head_].first + delay_s_ <= t + 1e-12) {
      out->has_packet = true;
      out->fresh = true;
      out->packet = queue_[head_].second;
      out->send_time = queue_[head_].first;
      ++head_;
    }
    if (out->has_packet) out->age_s = t - out->send_time;
  }

 private:
  double delay_s_ = 0.0, period_ = 0.01;
  long next_ = 0;
  std::vector<std::pair<double, Packet>> queue_;
  std::size_t head_ = 0;
};

inline LoopResult RunLoop(Operator* op, const LoopOptions& o) {
  FixedDelay<teleop::UplinkPacket> uplink;
  FixedDelay<teleop::DownlinkPacket> downlink;
  uplink.Reset(o.delay_s, 100.0);
  downlink.Reset(o.delay_s, 100.0);
  delay::Received<teleop::UplinkPacket> up_rx;
  delay::Received<teleop::DownlinkPacket> down_rx;

  LoopResult r;
  core::Pose X_ee = StartPose(), X_hand = StartPose();
  double theta = o.initial_angle, theta_grasp = 0.0, psi_grasp = 0.0;
  bool gripper = false, grasped = false;
  int last_phase = -1;
  const long steps = static_cast<long>(std::ceil(o.time_limit_s / o.dt));
  for (long k = 0; k <= steps; ++k) {
    const double t = k * o.dt;
    downlink.Step(t, &down_rx);
    OperatorInput in;
    in.time = t;
    in.feedback = &down_rx;
    in.X_hand = X_hand;
    OperatorOutput out;
    op->Step(in, &out);
    X_hand = out.X_cmd;  // a master that follows the operator's hand exactly
    if (o.record_stream) r.stream.push_back({t, out});
    if (out.mode_request >= 0) r.mode_requests.push_back({t, out});
    if (out.phase != last_phase) {
      r.phase_changes.emplace_back(t, out.phase);
      last_phase = out.phase;
    }
    r.final_phase = out.phase;
    if (uplink.SendDue(t)) {
      teleop::UplinkPacket p;
      p.send_time = t;
      p.X_cmd = out.X_cmd;
      p.V_cmd = out.V_cmd;
      p.gripper_closed = out.gripper_closed;
      p.mode_request = out.mode_request;
      uplink.Send(t, p);
    }
    uplink.Step(t, &up_rx);
    // the remote: follow the newest command, grasp, turn the valve with the hand
    if (up_rx.has_packet) {
      const teleop::UplinkPacket& cmd = up_rx.packet;
      core::Pose X_target = teleop::RotateAboutValveAxis(ValveFrame(), cmd.X_cmd,
                                                         o.assist_valve_rotation);
      X_target.p += o.assist_shift;
      if (o.frozen_remote || (grasped && o.valve_locked)) {
        // the hand stays where it is
      } else if (o.lag_tau_s <= 0.0) {
        X_ee = X_target;
      } else {
        const double a = std::min(1.0, o.dt / o.lag_tau_s);
        X_ee.p += a * (X_target.p - X_ee.p);
        X_ee.q = core::FromEigen(core::ToEigen(X_ee.q).slerp(
            a, core::ToEigen(core::QuatSameHemisphere(X_target.q, X_ee.q))));
      }
      if (cmd.gripper_closed && !gripper) {
        const double distance = (X_ee.p - HandleAt(theta).p).norm();
        r.grasp_attempt_distance.push_back(distance);
        if (o.task == teleop::TaskKind::kValve && distance <= o.grasp_tolerance_m) {
          grasped = true;
          theta_grasp = theta;
          psi_grasp = AngleAboutAxis(X_ee.p);
        }
      }
      if (!cmd.gripper_closed) grasped = false;
      gripper = cmd.gripper_closed;
    }
    if (grasped) {
      // hinge about −z: θ decreases as the angle about +z increases
      double dpsi = AngleAboutAxis(X_ee.p) - psi_grasp;
      dpsi = std::atan2(std::sin(dpsi), std::cos(dpsi));
      theta = theta_grasp - dpsi;
    }
    const teleop::TaskObjects objects = Objects(theta);
    const bool success = teleop::TaskSucceeded(o.task, X_ee, objects, o.criteria);
    if (success && !r.success) {
      r.success = true;
      r.completion_time = t;
    }
    if (out.done && !r.done) {
      r.done = true;
      r.done_time = t;
    }
    if (out.gave_up && !r.gave_up) {
      r.gave_up = true;
      r.gave_up_time = t;
    }
    if (downlink.SendDue(t)) {
      teleop::DownlinkPacket p;
      p.send_time = t;
      p.X_ee = X_ee;
      p.gripper_closed = gripper;
      p.grasped = grasped;
      p.success = success;
      p.objects = objects;
      downlink.Send(t, p);
    }
    if (o.stop_when_done && (r.done || r.gave_up)) break;
  }
  r.valve_angle = theta;
  r.tip_error = (X_ee.p - TargetPose().p).norm();
  return r;
}

}  // namespace teleassist::operators::testloop
