#include "teleassist/operators/min_jerk.hpp"

#include <cmath>

namespace teleassist::operators {

TimeScaling MinJerkScaling(double t, double t0, double duration) {
  TimeScaling out;
  if (t < t0) return out;
  if (!(duration > 0.0) || t >= t0 + duration) {
    out.s = 1.0;
    return out;
  }
  const double tau = (t - t0) / duration;
  const double tau2 = tau * tau, tau3 = tau2 * tau;
  // Eq. (MJ1), (MJ2) in Horner form
  out.s = tau3 * (10.0 + tau * (-15.0 + 6.0 * tau));
  out.ds = tau2 * (30.0 + tau * (-60.0 + 30.0 * tau)) / duration;
  out.dds = tau * (60.0 + tau * (-180.0 + 120.0 * tau)) / (duration * duration);
  return out;
}

void MinJerkStroke::Set(const core::Pose& from, const core::Pose& to, double t0, double duration) {
  from_ = from;
  to_ = to;
  to_.q = core::QuatSameHemisphere(to.q, from.q);
  dp_ = to_.p - from_.p;
  r_ = core::QuatLog(core::QuatMultiply(to_.q, core::QuatConjugate(from_.q)));
  t0_ = t0;
  duration_ = duration > 0.0 ? duration : 0.0;
}

void MinJerkStroke::Evaluate(double t, core::Pose* X, teleop::Vector6d* V) const {
  const TimeScaling sc = MinJerkScaling(t, t0_, duration_);
  if (X != nullptr) {
    if (sc.s >= 1.0) {
      *X = to_;  // the end pose exactly
    } else {
      X->p = from_.p + sc.s * dp_;
      // Eq. (MJ3)
      X->q = core::QuatMultiply(core::QuatExp(sc.s * r_), from_.q);
    }
  }
  if (V != nullptr) {
    V->head<3>() = sc.ds * dp_;
    V->tail<3>() = sc.ds * r_;
  }
}

core::Pose MinJerkStroke::PoseAt(double t) const {
  core::Pose X;
  Evaluate(t, &X, nullptr);
  return X;
}

teleop::Vector6d MinJerkStroke::TwistAt(double t) const {
  teleop::Vector6d V;
  Evaluate(t, nullptr, &V);
  return V;
}

void MinJerkArc::Set(const core::Pose& from, const Eigen::Vector3d& center,
                     const Eigen::Vector3d& axis, double angle, double t0, double duration) {
  from_ = from;
  center_ = center;
  const double n = axis.norm();
  axis_ = n > 0.0 ? Eigen::Vector3d(axis / n) : Eigen::Vector3d::UnitZ();
  angle_ = n > 0.0 ? angle : 0.0;
  t0_ = t0;
  duration_ = duration > 0.0 ? duration : 0.0;
}

void MinJerkArc::Evaluate(double t, core::Pose* X, teleop::Vector6d* V) const {
  const TimeScaling sc = MinJerkScaling(t, t0_, duration_);
  const Eigen::Vector3d r = (sc.s * angle_) * axis_;
  const Eigen::Matrix3d R = core::QuatToRotation(core::QuatExp(r));
  const Eigen::Vector3d p = center_ + R * (from_.p - center_);
  if (X != nullptr) {
    X->p = p;
    X->q = core::QuatMultiply(core::QuatExp(r), from_.q);
  }
  if (V != nullptr) {
    // Eq. (MJ4)
    const Eigen::Vector3d w = (sc.ds * angle_) * axis_;
    V->head<3>() = w.cross(p - center_);
    V->tail<3>() = w;
  }
}

core::Pose MinJerkArc::PoseAt(double t) const {
  core::Pose X;
  Evaluate(t, &X, nullptr);
  return X;
}

}  // namespace teleassist::operators
