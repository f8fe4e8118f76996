#include "teleassist/control/pose_space.hpp"

#include <cmath>
#include <stdexcept>

#include "checks.hpp"

namespace teleassist::control {
namespace {

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0.0, -v(2), v(1),  //
      v(2), 0.0, -v(0),   //
      -v(1), v(0), 0.0;
  return S;
}

}  // namespace

Eigen::Vector3d RotationError(const core::Quat4& q_ref, const core::Quat4& q) {
  return core::QuatLog(core::QuatMultiply(q_ref, core::QuatConjugate(q)));
}

Vector6d PoseError(const core::Pose& X_ref, const core::Pose& X) {
  Vector6d e;
  e.head<3>() = X_ref.p - X.p;
  e.tail<3>() = RotationError(X_ref.q, X.q);
  return e;
}

Eigen::Matrix3d So3LeftJacobianInverse(const Eigen::Vector3d& phi) {
  const double theta = phi.norm();
  const Eigen::Matrix3d S = Skew(phi);
  // c = 1/θ² − (1 + cos θ)/(2θ sin θ), with its series 1/12 + θ²/720 near 0
  double c;
  if (theta < 1e-4) {
    c = 1.0 / 12.0 + theta * theta / 720.0;
  } else {
    c = 1.0 / (theta * theta) - (1.0 + std::cos(theta)) / (2.0 * theta * std::sin(theta));
  }
  return Eigen::Matrix3d::Identity() - 0.5 * S + c * S * S;
}

Eigen::Matrix<double, 3, 4> QuatTangentProjection(const core::Quat4& q) {
  const double w = q(0), x = q(1), y = q(2), z = q(3);
  // 2·(columns 1..3 of the right-multiplication matrix Q_R(q), b ⊗ q = Q_R(q) b)ᵀ
  Eigen::Matrix<double, 3, 4> H;
  H << -x, w, -z, y,  //
      -y, z, w, -x,   //
      -z, -y, x, w;
  return 2.0 * H;
}

PoseChart::PoseChart(const core::Quat4& q_base) : q_base_(core::QuatNormalized(q_base)) {}

Vector6d PoseChart::ToTangent(const core::Pose& X) const {
  Vector6d x;
  x.head<3>() = X.p;
  x.tail<3>() = core::QuatLog(core::QuatMultiply(X.q, core::QuatConjugate(q_base_)));
  return x;
}

core::Pose PoseChart::FromTangent(const Vector6d& x) const {
  core::Pose X;
  X.p = x.head<3>();
  X.q = core::QuatMultiply(core::QuatExp(x.tail<3>()), q_base_);
  return X;
}

Vector6d PoseChart::TwistToTangent(const core::Pose& X, const Vector6d& V) const {
  const Eigen::Vector3d r = core::QuatLog(core::QuatMultiply(X.q, core::QuatConjugate(q_base_)));
  Vector6d xd;
  xd.head<3>() = V.head<3>();
  // d/dt Log(q ⊗ q_b*) = J_l⁻¹(r) ω for q̇ = ½ [0; ω] ⊗ q
  xd.tail<3>() = So3LeftJacobianInverse(r) * V.tail<3>();
  return xd;
}

Eigen::Matrix<double, 6, 7> PoseChart::Jacobian(
    const Eigen::Ref<const Eigen::VectorXd>& pose7) const {
  if (pose7.size() != 7) {
    throw std::invalid_argument("PoseChart::Jacobian(): pose has " + std::to_string(pose7.size()) +
                                " entries, expected 7 (x y z qw qx qy qz)");
  }
  const double norm = pose7.tail<4>().norm();
  if (!(norm > 0.0) || !std::isfinite(norm)) {
    throw std::invalid_argument("PoseChart::Jacobian(): quaternion has zero or non-finite norm");
  }
  const core::Quat4 q = pose7.tail<4>() / norm;
  const Eigen::Vector3d r = core::QuatLog(core::QuatMultiply(q, core::QuatConjugate(q_base_)));
  Eigen::Matrix<double, 6, 7> G = Eigen::Matrix<double, 6, 7>::Zero();
  G.topLeftCorner<3, 3>().setIdentity();
  // r = Log(Exp(δθ) ⊗ q ⊗ q_b*) = r_q + J_l⁻¹(r_q) δθ, δθ = H(q̂) dq / |q| (scale drops out)
  G.bottomRightCorner<3, 4>() = So3LeftJacobianInverse(r) * QuatTangentProjection(q) / norm;
  return G;
}

void PoseChart::GaussianToTangent(const Eigen::Ref<const Eigen::VectorXd>& mu7,
                                  const Eigen::Ref<const Eigen::MatrixXd>& Sigma7, Vector6d* mu6,
                                  Matrix6d* Sigma6) const {
  detail::RequireShape("PoseChart::GaussianToTangent()", "Sigma", Sigma7.rows(), Sigma7.cols(), 7,
                       7);
  if (mu7.size() != 7) {
    throw std::invalid_argument("PoseChart::GaussianToTangent(): mean has " +
                                std::to_string(mu7.size()) + " entries, expected 7");
  }
  const Eigen::Matrix<double, 6, 7> G = Jacobian(mu7);
  core::Pose mean;
  mean.p = mu7.head<3>();
  mean.q = mu7.tail<4>().normalized();
  *mu6 = ToTangent(mean);
  // delta method: Σ_6 = G Σ_7 Gᵀ, re-symmetrised
  const Matrix6d S = G * Sigma7 * G.transpose();
  *Sigma6 = 0.5 * (S + S.transpose());
}

}  // namespace teleassist::control
