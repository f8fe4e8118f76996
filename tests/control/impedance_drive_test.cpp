#include "teleassist/control/impedance_drive.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>

#include "synthetic_arm.hpp"
#include "testing.hpp"

namespace teleassist::control {
namespace {

using ::testing::HasSubstr;

constexpr double kTol = 1e-10;  // a few products of O(100) numbers

TEST(ImpedanceDriveTest, AtRestTheTorqueIsTheSpringThroughTheJacobianPlusBias) {
  std::mt19937 rng(83);
  core::ArmState arm = synthetic::RandomArm(rng);
  arm.qd.setZero();
  arm.V_WE.setZero();
  ImpedanceDrive drive;
  ImpedanceOutput out;
  const ImpedanceOptions options;
  drive.Reset(synthetic::WideLimits(), options, &out);
  ImpedanceInput in;
  in.arm = &arm;
  const Eigen::Vector3d dp(0.02, -0.01, 0.03), dr(0.05, 0.02, -0.04);
  in.X_hand.p = arm.X_WE.p + dp;
  in.X_hand.q = core::QuatMultiply(core::QuatExp(dr), arm.X_WE.q);
  ASSERT_EQ(drive.Step(in, &out), core::Status::kOk);
  Vector6d dx;
  dx << dp, dr;
  const Eigen::VectorXd expected =
      arm.J.transpose() * options.stiffness.cwiseProduct(dx) + arm.bias;
  EXPECT_TRUE(testing::CompareMatrices(out.tau, expected, kTol));
  EXPECT_TRUE(testing::CompareMatrices(out.error, dx, 1e-12));
}

TEST(ImpedanceDriveTest, DampsRelativeVelocityAndJointVelocity) {
  std::mt19937 rng(89);
  const core::ArmState arm = synthetic::RandomArm(rng);
  ImpedanceOptions options;
  options.stiffness.setZero();
  ImpedanceDrive drive;
  ImpedanceOutput out;
  drive.Reset(synthetic::WideLimits(), options, &out);
  ImpedanceInput in;
  in.arm = &arm;
  in.X_hand = arm.X_WE;
  in.V_hand = synthetic::RandomMatrix(6, 1, rng);
  ASSERT_EQ(drive.Step(in, &out), core::Status::kOk);
  const Eigen::VectorXd expected =
      arm.J.transpose() * options.damping.cwiseProduct(in.V_hand - arm.V_WE) -
      options.joint_damping * arm.qd + arm.bias;
  EXPECT_TRUE(testing::CompareMatrices(out.tau, expected, kTol));
}

TEST(ImpedanceDriveTest, TorqueLimitsAreRespectedAndCounted) {
  std::mt19937 rng(97);
  const core::ArmState arm = synthetic::RandomArm(rng);
  ImpedanceDrive drive;
  ImpedanceOutput out;
  drive.Reset(synthetic::WideLimits(7, 2.0), {}, &out);
  ImpedanceInput in;
  in.arm = &arm;
  in.X_hand = arm.X_WE;
  in.X_hand.p.x() += 0.5;
  EXPECT_EQ(drive.Step(in, &out), core::Status::kSaturated);
  EXPECT_GT(out.saturated_joints, 0);
  EXPECT_EQ(out.saturated_ticks, 1);
  EXPECT_LE(out.tau.cwiseAbs().maxCoeff(), 2.0);
  core::ArmLimits bad = synthetic::WideLimits();
  bad.tau_max(0) = -1.0;
  try {
    drive.Reset(bad);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("ImpedanceDrive::Reset(): limits.tau_max(0) must be positive"));
  }
  in.arm = nullptr;
  drive.Reset(synthetic::WideLimits(), {}, &out);
  EXPECT_EQ(drive.Step(in, &out), core::Status::kSizeMismatch);
}

}  // namespace
}  // namespace teleassist::control
