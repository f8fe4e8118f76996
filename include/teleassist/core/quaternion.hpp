#pragma once
/// @file
/// Poses as position + unit quaternion, with quaternions stored as Eigen::Vector4d in the order
/// (w, x, y, z): the layout the model's Gaussians use (paper Sec. II-B treats them as 4-vectors).

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace teleassist::core {

/// Quaternion as a 4-vector (w, x, y, z).
using Quat4 = Eigen::Vector4d;

/// A pose: position p (m) and unit quaternion q (w, x, y, z) of a frame in a parent frame.
struct Pose {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Quat4 q = Quat4(1.0, 0.0, 0.0, 0.0);

  /// The 7-vector [p; q] used as a model observation.
  Eigen::Matrix<double, 7, 1> AsVector() const;
  static Pose FromVector(const Eigen::Ref<const Eigen::VectorXd>& v7);
  Eigen::Isometry3d AsIsometry() const;
  static Pose FromIsometry(const Eigen::Isometry3d& X);
};

Eigen::Quaterniond ToEigen(const Quat4& q);
Quat4 FromEigen(const Eigen::Quaterniond& q);

/// Left-multiplication matrix Q_L(q) with Q_L(a) b = a ⊗ b:
/// [[w,−x,−y,−z],[x,w,−z,y],[y,z,w,−x],[z,−y,x,w]] (paper Eq. 1, E_j).
Eigen::Matrix4d QuatLeftMatrix(const Quat4& q);
/// Hamilton product a ⊗ b.
Quat4 QuatMultiply(const Quat4& a, const Quat4& b);
Quat4 QuatConjugate(const Quat4& q);
/// Rotation matrix of a unit quaternion.
Eigen::Matrix3d QuatToRotation(const Quat4& q);
/// Normalises q; @throws std::invalid_argument when |q| is zero or not finite.
Quat4 QuatNormalized(const Quat4& q);
/// Returns q or −q, whichever lies in the hemisphere of `reference` (non-negative dot product).
/// The one hemisphere rule of the code base (docs/FORMATS.md, "Quaternion signs").
Quat4 QuatSameHemisphere(const Quat4& q, const Quat4& reference);
/// The canonical sign of a rotation: q or −q with w > 0; when w = 0, the first non-zero of
/// (x, y, z) positive. QuatCanonical(q) == QuatCanonical(−q) exactly.
Quat4 QuatCanonical(const Quat4& q);
/// Log map of a unit quaternion to a rotation vector θ·axis (rad), using the shorter rotation.
Eigen::Vector3d QuatLog(const Quat4& q);
/// Exp map of a rotation vector θ·axis to a unit quaternion.
Quat4 QuatExp(const Eigen::Vector3d& rotation_vector);

}  // namespace teleassist::core
