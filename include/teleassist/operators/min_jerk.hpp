#pragma once
/// @file
/// Minimum-jerk strokes: the smooth point-to-point movements people make (Flash & Hogan 1985).
/// A stroke of duration T starting at t0 follows the quintic time scaling
///
///   τ = (t − t0) / T ∈ [0, 1],   s(τ) = 10τ³ − 15τ⁴ + 6τ⁵                          (MJ1)
///   ṡ = (30τ² − 60τ³ + 30τ⁴) / T,   s̈ = (60τ − 180τ² + 120τ³) / T²                   (MJ2)
///
/// so position, velocity and acceleration are continuous, velocity and acceleration vanish at both
/// ends, and the peak speed, at τ = 1/2, is 1.875 · distance / T. The position moves on the
/// straight line p(t) = p0 + s(t) (p1 − p0); the orientation slerps along the same parameter
/// (shorter way):
///
///   r = Log(q1 ⊗ q0*)   (rotation vector in W),   q(t) = Exp(s(t) r) ⊗ q0,   ω(t) = ṡ(t) r. (MJ3)
///
/// MinJerkArc moves a pose rigidly about a fixed axis line instead (the hand turning a valve):
///
///   X(t) = Rot(a, s(t) φ) about the line through c,   ω = ṡ φ a,   v = ω × (p(t) − c).   (MJ4)
///
/// Before t0 both hold the start pose, after t0 + T the end pose (zero twist). Evaluation is cheap,
/// allocation-free and never throws (per-tick use).

#include <Eigen/Core>

#include "teleassist/core/quaternion.hpp"
#include "teleassist/teleop/packets.hpp"

namespace teleassist::operators {

/// s(τ) of Eq. (MJ1) and its time derivatives (MJ2), clamped outside [t0, t0 + T]: s = 0 before,
/// s = 1 after, ṡ = s̈ = 0 outside. A duration <= 0 is a step at t0.
struct TimeScaling {
  double s = 0.0;    ///< progress in [0, 1]
  double ds = 0.0;   ///< ṡ (1/s)
  double dds = 0.0;  ///< s̈ (1/s²)
};
TimeScaling MinJerkScaling(double t, double t0, double duration);

/// A straight-line, slerped minimum-jerk stroke between two poses (Eqs. MJ1–MJ3).
class MinJerkStroke {
 public:
  MinJerkStroke() = default;
  /// From `from` at t0 to `to` at t0 + duration. `to`'s quaternion is taken in the hemisphere of
  /// `from`'s, so the rotation is the shorter one and the end pose equals ±to.q.
  void Set(const core::Pose& from, const core::Pose& to, double t0, double duration);
  /// Pose and twist [v; ω] (W) at time t; either pointer may be null.
  void Evaluate(double t, core::Pose* X, teleop::Vector6d* V) const;
  core::Pose PoseAt(double t) const;
  teleop::Vector6d TwistAt(double t) const;

  const core::Pose& from() const { return from_; }
  const core::Pose& to() const { return to_; }
  double start_time() const { return t0_; }
  double duration() const { return duration_; }
  double end_time() const { return t0_ + duration_; }
  double distance() const { return dp_.norm(); }  ///< |p1 − p0| (m)
  double angle() const { return r_.norm(); }      ///< rotation angle (rad)

 private:
  core::Pose from_, to_;
  Eigen::Vector3d dp_ = Eigen::Vector3d::Zero();  // p1 − p0
  Eigen::Vector3d r_ = Eigen::Vector3d::Zero();   // Log(q1 ⊗ q0*), in W
  double t0_ = 0.0, duration_ = 0.0;
};

/// A minimum-jerk rotation of a pose about a fixed axis line (Eq. MJ4).
class MinJerkArc {
 public:
  MinJerkArc() = default;
  /// Turns `from` by `angle` (rad, right-handed about `axis`) about the line through `center`
  /// along `axis` (normalised here; a zero axis gives no rotation), from t0 to t0 + duration.
  void Set(const core::Pose& from, const Eigen::Vector3d& center, const Eigen::Vector3d& axis,
           double angle, double t0, double duration);
  void Evaluate(double t, core::Pose* X, teleop::Vector6d* V) const;
  core::Pose PoseAt(double t) const;

  const core::Pose& from() const { return from_; }
  double angle() const { return angle_; }
  double start_time() const { return t0_; }
  double end_time() const { return t0_ + duration_; }

 private:
  core::Pose from_;
  Eigen::Vector3d center_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis_ = Eigen::Vector3d::UnitZ();
  double angle_ = 0.0, t0_ = 0.0, duration_ = 0.0;
};

}  // namespace teleassist::operators
