#include "teleassist/core/quaternion.hpp"

#include <cmath>
#include <stdexcept>

namespace teleassist::core {

Eigen::Matrix<double, 7, 1> Pose::AsVector() const {
  Eigen::Matrix<double, 7, 1> v;
  v << p, q;
  return v;
}

Pose Pose::FromVector(const Eigen::Ref<const Eigen::VectorXd>& v7) {
  if (v7.size() != 7) {
    throw std::invalid_argument("Pose::FromVector(): got " + std::to_string(v7.size()) +
                                " entries, expected 7 (x y z qw qx qy qz)");
  }
  Pose pose;
  pose.p = v7.head<3>();
  pose.q = v7.tail<4>();
  return pose;
}

Eigen::Isometry3d Pose::AsIsometry() const {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = QuatToRotation(q);
  X.translation() = p;
  return X;
}

Pose Pose::FromIsometry(const Eigen::Isometry3d& X) {
  Pose pose;
  pose.p = X.translation();
  pose.q = FromEigen(Eigen::Quaterniond(X.rotation()));
  return pose;
}

Eigen::Quaterniond ToEigen(const Quat4& q) { return Eigen::Quaterniond(q(0), q(1), q(2), q(3)); }

Quat4 FromEigen(const Eigen::Quaterniond& q) { return Quat4(q.w(), q.x(), q.y(), q.z()); }

Eigen::Matrix4d QuatLeftMatrix(const Quat4& q) {
  const double w = q(0), x = q(1), y = q(2), z = q(3);
  Eigen::Matrix4d E;
  E << w, -x, -y, -z,  //
      x, w, -z, y,     //
      y, z, w, -x,     //
      z, -y, x, w;
  return E;
}

Quat4 QuatMultiply(const Quat4& a, const Quat4& b) { return QuatLeftMatrix(a) * b; }

Quat4 QuatConjugate(const Quat4& q) { return Quat4(q(0), -q(1), -q(2), -q(3)); }

Eigen::Matrix3d QuatToRotation(const Quat4& q) {
  return ToEigen(q).normalized().toRotationMatrix();
}

Quat4 QuatNormalized(const Quat4& q) {
  const double n = q.norm();
  if (!(n > 0.0) || !std::isfinite(n)) {
    throw std::invalid_argument("QuatNormalized(): quaternion has zero or non-finite norm");
  }
  return q / n;
}

Quat4 QuatSameHemisphere(const Quat4& q, const Quat4& reference) {
  return q.dot(reference) < 0.0 ? Quat4(-q) : q;
}

Quat4 QuatCanonical(const Quat4& q) {
  for (int k = 0; k < 4; ++k) {
    if (q(k) > 0.0) return q;
    if (q(k) < 0.0) return -q;
  }
  return q;  // zero (or NaN) quaternion: nothing to choose
}

Eigen::Vector3d QuatLog(const Quat4& q_in) {
  // shorter rotation: w >= 0
  const Quat4 q = q_in(0) < 0.0 ? Quat4(-q_in) : q_in;
  const Eigen::Vector3d v = q.tail<3>();
  const double s = v.norm();
  if (s < 1e-12) return 2.0 * v;  // first order: θ ≈ 2 |v|
  const double theta = 2.0 * std::atan2(s, q(0));
  return (theta / s) * v;
}

Quat4 QuatExp(const Eigen::Vector3d& r) {
  const double theta = r.norm();
  if (theta < 1e-12) {
    Quat4 q(1.0, 0.5 * r(0), 0.5 * r(1), 0.5 * r(2));
    return q.normalized();
  }
  const double half = 0.5 * theta;
  Quat4 q;
  q(0) = std::cos(half);
  q.tail<3>() = (std::sin(half) / theta) * r;
  return q;
}

}  // namespace teleassist::core
