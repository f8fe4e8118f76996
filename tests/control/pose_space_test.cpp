#include "teleassist/control/pose_space.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "synthetic_arm.hpp"
#include "testing.hpp"

namespace teleassist::control {
namespace {

using core::Quat4;
using synthetic::RandomUnitQuat;

constexpr double kTol = 1e-12;  // round-off in a handful of products
// central differences with step h = 1e-6 on smooth maps: truncation O(h²) and round-off
// O(eps/h) ≈ 1e-10 on O(1) derivatives
constexpr double kFdStep = 1e-6;
constexpr double kFdTol = 1e-8;

TEST(PoseSpaceTest, SmallRotationErrorIsItsRotationVector) {
  // q_ref = Exp(δ) ⊗ q: the error is δ (world frame), whatever q is
  std::mt19937 rng(31);
  for (int i = 0; i < 20; ++i) {
    const Quat4 q = RandomUnitQuat(rng);
    const Eigen::Vector3d delta = 0.01 * synthetic::RandomMatrix(3, 1, rng);
    const Quat4 q_ref = core::QuatMultiply(core::QuatExp(delta), q);
    EXPECT_TRUE(testing::CompareMatrices(RotationError(q_ref, q), delta, kTol));
    // sign of either quaternion does not matter (same rotation)
    EXPECT_TRUE(testing::CompareMatrices(RotationError(-q_ref, q), delta, kTol));
  }
  // 0.1 rad about world z between two poses, plus a translation
  core::Pose X, X_ref;
  X.q = Quat4(std::cos(0.4), std::sin(0.4), 0.0, 0.0);  // 0.8 rad about x
  X_ref.q = core::QuatMultiply(Quat4(std::cos(0.05), 0.0, 0.0, std::sin(0.05)), X.q);
  X_ref.p = Eigen::Vector3d(0.01, 0.02, -0.03);
  Vector6d expected;
  expected << 0.01, 0.02, -0.03, 0.0, 0.0, 0.1;
  EXPECT_TRUE(testing::CompareMatrices(PoseError(X_ref, X), expected, kTol));
}

TEST(PoseSpaceTest, LeftJacobianInverseMatchesFiniteDifferences) {
  std::mt19937 rng(37);
  for (double scale : {1e-6, 0.3, 1.5, 2.8}) {
    const Eigen::Vector3d phi = scale * synthetic::RandomMatrix(3, 1, rng).normalized();
    const Quat4 q_phi = core::QuatExp(phi);
    Eigen::Matrix3d fd;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d e = kFdStep * Eigen::Vector3d::Unit(k);
      const Eigen::Vector3d plus = core::QuatLog(core::QuatMultiply(core::QuatExp(e), q_phi));
      const Eigen::Vector3d minus = core::QuatLog(core::QuatMultiply(core::QuatExp(-e), q_phi));
      fd.col(k) = (plus - minus) / (2.0 * kFdStep);
    }
    EXPECT_TRUE(testing::CompareMatrices(So3LeftJacobianInverse(phi), fd, kFdTol))
        << "|phi| = " << scale;
  }
}

TEST(PoseSpaceTest, ChartJacobianMatchesFiniteDifferencesAndDropsTheNorm) {
  std::mt19937 rng(41);
  const PoseChart chart(RandomUnitQuat(rng));
  for (int i = 0; i < 10; ++i) {
    // orientations within ~60° of the base, quaternion not normalised
    const Quat4 q =
        1.3 *
        core::QuatMultiply(core::QuatExp(0.5 * synthetic::RandomMatrix(3, 1, rng)), chart.base());
    Eigen::Matrix<double, 7, 1> x;
    x << synthetic::RandomMatrix(3, 1, rng), q;
    const Eigen::Matrix<double, 6, 7> G = chart.Jacobian(x);
    Eigen::Matrix<double, 6, 7> fd;
    for (int k = 0; k < 7; ++k) {
      Eigen::Matrix<double, 7, 1> xp = x, xm = x;
      xp(k) += kFdStep;
      xm(k) -= kFdStep;
      fd.col(k) = (chart.ToTangent(core::Pose::FromVector(xp)) -
                   chart.ToTangent(core::Pose::FromVector(xm))) /
                  (2.0 * kFdStep);
    }
    EXPECT_TRUE(testing::CompareMatrices(G, fd, kFdTol));
    // the radial direction of the quaternion carries no rotation: H q = 0
    EXPECT_LT((G.rightCols<4>() * q).norm(), kTol);
  }
}

TEST(PoseSpaceTest, GaussianToTangentIsTheDeltaMethod) {
  // an isotropic 0.05 rad rotation spread about a mean q: Σ_q = (1/4)·0.05²·(I − q qᵀ) in the
  // quaternion's tangent plane maps to 0.05²·I in the chart at q (H(q)H(q)ᵀ = 4I)
  std::mt19937 rng(43);
  const Quat4 q = RandomUnitQuat(rng);
  const PoseChart chart(q);
  Eigen::Matrix<double, 7, 1> mu;
  mu << 0.1, 0.2, 0.3, q;
  Eigen::Matrix<double, 7, 7> Sigma = Eigen::Matrix<double, 7, 7>::Zero();
  Sigma.topLeftCorner<3, 3>() = 1e-4 * Eigen::Matrix3d::Identity();
  const double s = 0.05;
  Sigma.bottomRightCorner<4, 4>() =
      0.25 * s * s * (Eigen::Matrix4d::Identity() - q * q.transpose());
  // a radial (norm) variance must be ignored
  Sigma.bottomRightCorner<4, 4>() += 0.3 * q * q.transpose();
  Vector6d mu6;
  Matrix6d Sigma6;
  chart.GaussianToTangent(mu, Sigma, &mu6, &Sigma6);
  Matrix6d expected = Matrix6d::Zero();
  expected.topLeftCorner<3, 3>() = 1e-4 * Eigen::Matrix3d::Identity();
  expected.bottomRightCorner<3, 3>() = s * s * Eigen::Matrix3d::Identity();
  EXPECT_TRUE(testing::CompareMatrices(Sigma6, expected, kTol));
  EXPECT_TRUE(testing::CompareMatrices(mu6.tail<3>(), Eigen::Vector3d::Zero(), kTol));
  EXPECT_THROW(chart.GaussianToTangent(mu.head<6>(), Sigma, &mu6, &Sigma6), std::invalid_argument);
}

TEST(PoseSpaceTest, ChartRoundTripAndTangentVelocity) {
  std::mt19937 rng(47);
  const PoseChart chart(RandomUnitQuat(rng));
  for (int i = 0; i < 10; ++i) {
    core::Pose X;
    X.p = synthetic::RandomMatrix(3, 1, rng);
    X.q = core::QuatMultiply(core::QuatExp(0.8 * synthetic::RandomMatrix(3, 1, rng)), chart.base());
    const core::Pose back = chart.FromTangent(chart.ToTangent(X));
    EXPECT_LT(std::abs(std::abs(back.q.dot(X.q)) - 1.0), kTol);
    // d/dt ToTangent along q(t) = Exp(ω t) ⊗ q equals TwistToTangent
    Vector6d V;
    V << synthetic::RandomMatrix(3, 1, rng), synthetic::RandomMatrix(3, 1, rng);
    core::Pose Xp = X, Xm = X;
    Xp.p += kFdStep * V.head<3>();
    Xm.p -= kFdStep * V.head<3>();
    Xp.q = core::QuatMultiply(core::QuatExp(kFdStep * V.tail<3>()), X.q);
    Xm.q = core::QuatMultiply(core::QuatExp(-kFdStep * V.tail<3>()), X.q);
    const Vector6d fd = (chart.ToTangent(Xp) - chart.ToTangent(Xm)) / (2.0 * kFdStep);
    EXPECT_TRUE(testing::CompareMatrices(chart.TwistToTangent(X, V), fd, kFdTol));
  }
}

}  // namespace
}  // namespace teleassist::control
