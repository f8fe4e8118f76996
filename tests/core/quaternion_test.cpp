#include "teleassist/core/quaternion.hpp"

#include <gtest/gtest.h>

#include <random>

#include "testing.hpp"

namespace teleassist::core {
namespace {

constexpr double kTol = 1e-12;  // double round-off over a handful of products

Quat4 RandomUnitQuat(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Quat4 q(n(rng), n(rng), n(rng), n(rng));
  return q.normalized();
}

TEST(QuaternionTest, LeftMatrixIsHamiltonProduct) {
  std::mt19937 rng(7);
  for (int i = 0; i < 50; ++i) {
    const Quat4 a = RandomUnitQuat(rng), b = RandomUnitQuat(rng);
    const Eigen::Quaterniond expected = ToEigen(a) * ToEigen(b);
    EXPECT_TRUE(testing::CompareMatrices(QuatLeftMatrix(a) * b, FromEigen(expected), kTol));
    // a unit quaternion's left matrix is orthonormal, so its inverse is its transpose
    EXPECT_TRUE(testing::CompareMatrices(QuatLeftMatrix(a).transpose() * QuatLeftMatrix(a),
                                         Eigen::Matrix4d::Identity(), kTol));
  }
}

TEST(QuaternionTest, LogExpRoundTrip) {
  std::mt19937 rng(11);
  for (int i = 0; i < 50; ++i) {
    Quat4 q = RandomUnitQuat(rng);
    if (q(0) < 0) q = -q;
    EXPECT_TRUE(testing::CompareMatrices(QuatExp(QuatLog(q)), q, 1e-10));
  }
  // a rotation of 0.3 rad about z
  const Quat4 qz(std::cos(0.15), 0, 0, std::sin(0.15));
  EXPECT_TRUE(testing::CompareMatrices(QuatLog(qz), Eigen::Vector3d(0, 0, 0.3), kTol));
  EXPECT_TRUE(testing::CompareMatrices(QuatLog(-qz), Eigen::Vector3d(0, 0, 0.3), kTol));
}

TEST(QuaternionTest, HemisphereAndNormalise) {
  const Quat4 q(0.5, 0.5, 0.5, 0.5);
  EXPECT_TRUE(testing::CompareMatrices(QuatSameHemisphere(-q, q), q, 0.0));
  EXPECT_TRUE(testing::CompareMatrices(QuatNormalized(2.0 * q), q, kTol));
  EXPECT_THROW(QuatNormalized(Quat4::Zero()), std::invalid_argument);
}

TEST(QuaternionTest, CanonicalSignIsTheSameForBothSigns) {
  // w decides; at w = 0 the first non-zero of x, y, z does (a half-turn about an axis)
  const Quat4 cases[] = {Quat4(0.5, -0.5, 0.5, 0.5), Quat4(-0.5, 0.5, 0.5, 0.5),
                         Quat4(0.0, -1.0, 0.0, 0.0), Quat4(0.0, 0.0, -0.6, 0.8)};
  for (const Quat4& q : cases) {
    const Quat4 c = QuatCanonical(q);
    EXPECT_TRUE(testing::CompareMatrices(QuatCanonical(-q), c, 0.0));
    EXPECT_TRUE(c == q || c == Quat4(-q));
    const int first = c(0) != 0.0 ? 0 : (c(1) != 0.0 ? 1 : (c(2) != 0.0 ? 2 : 3));
    EXPECT_GT(c(first), 0.0);
  }
}

TEST(QuaternionTest, PoseIsometryRoundTrip) {
  Pose pose;
  pose.p = Eigen::Vector3d(0.1, -0.2, 0.3);
  pose.q = Quat4(0.5, 0.5, 0.5, 0.5);
  const Pose back = Pose::FromIsometry(pose.AsIsometry());
  EXPECT_TRUE(testing::CompareMatrices(back.AsVector(), pose.AsVector(), kTol));
  EXPECT_THROW(Pose::FromVector(Eigen::VectorXd::Zero(6)), std::invalid_argument);
}

}  // namespace
}  // namespace teleassist::core
