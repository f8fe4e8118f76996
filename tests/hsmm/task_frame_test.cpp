#include "teleassist/hsmm/task_frame.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "testing.hpp"

namespace teleassist::hsmm {
namespace {

constexpr double kTol = 1e-12;  // products of a few unit-norm matrices

core::Pose RandomPose(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  core::Pose X;
  X.p = Eigen::Vector3d(n(rng), n(rng), n(rng));
  X.q = core::Quat4(n(rng), n(rng), n(rng), n(rng)).normalized();
  return X;
}

TEST(TaskFrameTest, LocalPoseIsPoseInFrame) {
  std::mt19937 rng(21);
  for (int trial = 0; trial < 20; ++trial) {
    const core::Pose X_WF = RandomPose(rng), X_WE = RandomPose(rng);
    const TaskFrame frame = MakeTaskFrame(X_WF, 7);
    EXPECT_TRUE(testing::CompareMatrices(frame.A.transpose() * frame.A,
                                         Eigen::MatrixXd::Identity(14, 14), kTol));
    Eigen::VectorXd xi(14);
    xi << X_WE.AsVector(), X_WE.AsVector();
    const Eigen::VectorXd local = ToLocal(frame, xi);
    // input part untouched, output part = X_FE = X_WF⁻¹ X_WE
    EXPECT_TRUE(testing::CompareMatrices(local.head(7), X_WE.AsVector(), kTol));
    const Eigen::Isometry3d X_FE = X_WF.AsIsometry().inverse() * X_WE.AsIsometry();
    EXPECT_TRUE(testing::CompareMatrices(local.segment<3>(7), X_FE.translation(), kTol));
    const core::Quat4 q_FE = core::QuatMultiply(core::QuatConjugate(X_WF.q), X_WE.q);
    EXPECT_TRUE(testing::CompareMatrices(local.tail<4>(), q_FE, kTol));
    EXPECT_TRUE(
        testing::CompareMatrices(core::QuatToRotation(local.tail<4>()), X_FE.rotation(), 1e-12));
    EXPECT_TRUE(testing::CompareMatrices(ToGlobal(frame, local), xi, kTol));
  }
}

TEST(TaskFrameTest, PhaseInputLayout) {
  std::mt19937 rng(22);
  const core::Pose X_WF = RandomPose(rng);
  const TaskFrame frame = MakeTaskFrame(X_WF, 1);
  ASSERT_EQ(frame.dim(), 8);
  EXPECT_EQ(frame.A(0, 0), 1.0);
  EXPECT_TRUE(testing::CompareMatrices(frame.b.segment<3>(1), X_WF.p, 0.0));
  EXPECT_THROW(ToLocal(frame, Eigen::MatrixXd::Zero(14, 1)), std::invalid_argument);
}

TEST(TaskFrameTest, QuaternionContinuity) {
  Eigen::MatrixXd data(5, 4);
  const core::Quat4 q(1.0, 0.0, 0.0, 0.0);
  const core::Quat4 r(std::cos(0.1), std::sin(0.1), 0.0, 0.0);
  data.col(0) << 9.0, 2.0 * q;
  data.col(1) << 9.0, -r;
  data.col(2) << 9.0, r;
  data.col(3) << 9.0, -q;
  MakeQuaternionsContinuous(data, 1);
  for (int c = 0; c < 4; ++c) {
    EXPECT_NEAR((data.block<4, 1>(1, c).norm()), 1.0, kTol);
    EXPECT_GT(data(1, c), 0.0);
    EXPECT_EQ(data(0, c), 9.0);
  }
  // the first column follows the reference hemisphere
  MakeQuaternionsContinuous(data, 1, -q);
  EXPECT_LT(data(1, 0), 0.0);
  EXPECT_LT(data(1, 3), 0.0);
  EXPECT_THROW(MakeQuaternionsContinuous(data, 2), std::invalid_argument);
}

}  // namespace
}  // namespace teleassist::hsmm
