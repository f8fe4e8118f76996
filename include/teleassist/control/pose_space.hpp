#pragma once
/// @file
/// Pose-space errors and the tangent-space chart in which orientation is tracked (paper Sec. II-E,
/// docs/ALGORITHMS.md "Tracking"): position stays Cartesian, orientation becomes a rotation vector.
///
/// Convention (left / world-frame, "spatial"): the rotation error of q relative to q_ref is
/// RotationError(q_ref, q) = Log(q_ref ⊗ q*), the rotation vector (rad, expressed in the world
/// frame W) of the rotation that carries q onto q_ref. Its time derivative at zero error is the
/// world-frame angular velocity ω_W, which is what MuJoCo's site Jacobian rows 3..5 and
/// core::ArmState::V_WE use, so a tangent-space acceleration maps onto the Jacobian without a frame
/// change.
///
/// A chart at a base orientation q_b writes an orientation q as r = Log(q ⊗ q_b*) (3). Gaussians
/// over the 7-D pose [p; q] (quaternion as a Euclidean 4-vector, paper Eq. 1) are mapped into the
/// chart by the delta method: Σ_6 = G Σ_7 Gᵀ with G = blkdiag(I_3, J_l⁻¹(r_μ) H(μ_q)), where H(μ) =
/// 2·[columns 1..3 of Q_R(μ)]ᵀ (3×4) is the derivative of δθ in q = Exp(δθ) ⊗ μ, and J_l⁻¹ the
/// inverse left Jacobian of SO(3). H μ = 0: the radial (norm) direction of the quaternion carries
/// no rotation and is dropped, which is exactly what the unit-norm constraint asks for; this is
/// marginalising the radial component (conditioning on it instead, Gᵀ Λ G on the precision, agrees
/// to first order when the data lie on the sphere, as they do up to the covariance regularisation).

#include <Eigen/Core>

#include "teleassist/core/quaternion.hpp"

namespace teleassist::control {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

/// Log(q_ref ⊗ q*) (3, rad, world frame): the rotation carrying q onto q_ref, shorter way round.
Eigen::Vector3d RotationError(const core::Quat4& q_ref, const core::Quat4& q);

/// [p_ref − p; Log(q_ref ⊗ q*)] (6): translation (m) and rotation (rad) carrying X onto X_ref.
Vector6d PoseError(const core::Pose& X_ref, const core::Pose& X);

/// Inverse left Jacobian of SO(3) at rotation vector φ (3×3):
/// J_l⁻¹ = I − ½[φ]× + (1/θ² − (1 + cos θ)/(2θ sin θ))[φ]×², so that
/// Log(Exp(δ) Exp(φ)) = φ + J_l⁻¹(φ) δ + O(|δ|²). Valid for θ = |φ| < π.
Eigen::Matrix3d So3LeftJacobianInverse(const Eigen::Vector3d& phi);

/// H(q) (3×4): derivative of the world-frame rotation vector δθ with respect to the quaternion
/// components where q + dq = Exp(δθ) ⊗ q to first order; H q = 0. @pre |q| = 1.
Eigen::Matrix<double, 3, 4> QuatTangentProjection(const core::Quat4& q);

/// A tangent chart of the pose space at a base orientation q_b: x = [p; Log(q ⊗ q_b*)] (6).
/// Accurate for orientations within a few tens of degrees of q_b (the double integrator treats r̈ as
/// the angular acceleration, exact at r = 0); re-centre the chart when re-planning.
class PoseChart {
 public:
  /// Chart at the identity orientation.
  PoseChart() = default;
  /// @throws std::invalid_argument when q_base has zero or non-finite norm (it is normalised).
  explicit PoseChart(const core::Quat4& q_base);

  const core::Quat4& base() const { return q_base_; }

  /// [p; Log(q ⊗ q_b*)] (6).
  Vector6d ToTangent(const core::Pose& X) const;
  /// Inverse of ToTangent: p, Exp(r) ⊗ q_b.
  core::Pose FromTangent(const Vector6d& x) const;
  /// Tangent velocity [v; J_l⁻¹(r) ω] (6) of a frame at pose X with twist V = [v; ω] (world frame).
  Vector6d TwistToTangent(const core::Pose& X, const Vector6d& V) const;
  /// Jacobian of ToTangent with respect to the 7-vector [p; q] at `pose7` (6×7); the quaternion
  /// need not be unit (the map is invariant to its scale).
  Eigen::Matrix<double, 6, 7> Jacobian(const Eigen::Ref<const Eigen::VectorXd>& pose7) const;

  /// Maps N(mu7, Sigma7) on [p; q] (7, 7×7) to N(mu6, Sigma6) in the chart by the delta method
  /// (file comment). The mean quaternion is normalised first. Sigma6 is re-symmetrised.
  /// @throws std::invalid_argument on sizes other than 7 and 7×7, or a zero mean quaternion.
  void GaussianToTangent(const Eigen::Ref<const Eigen::VectorXd>& mu7,
                         const Eigen::Ref<const Eigen::MatrixXd>& Sigma7, Vector6d* mu6,
                         Matrix6d* Sigma6) const;

 private:
  core::Quat4 q_base_ = core::Quat4(1.0, 0.0, 0.0, 0.0);
};

}  // namespace teleassist::control
