#include "teleassist/control/pose_regulator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "synthetic_arm.hpp"
#include "testing.hpp"

namespace teleassist::control {
namespace {

constexpr double kTol = 1e-9;  // gains of O(1e3) times O(1e-2) errors, round-off level

PoseRegulatorInput IsotropicInput(const core::Quat4& q, double s_p, double s_r) {
  PoseRegulatorInput in;
  in.mu << 0.4, -0.2, 0.3, q;
  in.Sigma.setZero();
  in.Sigma.topLeftCorner<3, 3>() = s_p * s_p * Eigen::Matrix3d::Identity();
  // rotation spread s_r (rad) in the quaternion's tangent plane (see pose_space_test)
  in.Sigma.bottomRightCorner<4, 4>() =
      0.25 * s_r * s_r * (Eigen::Matrix4d::Identity() - q * q.transpose()) +
      1e-3 * q * q.transpose();
  in.X_WE.p = in.mu.head<3>();
  in.X_WE.q = q;
  return in;
}

TEST(PoseRegulatorTest, GainsFollowThePrecisionAndActAgainstTheError) {
  std::mt19937 rng(53);
  const double dt = 0.01, r = 1e-3, s_p = 0.02, s_r = 0.1;
  PoseRegulator reg(dt, r);
  const core::Quat4 q = synthetic::RandomUnitQuat(rng);
  PoseRegulatorInput in = IsotropicInput(q, s_p, s_r);
  const Eigen::Vector3d dp(0.01, -0.02, 0.005), dr(0.02, 0.0, -0.01);
  in.X_WE.p += dp;
  in.X_WE.q = core::QuatMultiply(core::QuatExp(dr), q);
  PoseRegulatorOutput out;
  ASSERT_EQ(reg.Step(in, &out), core::Status::kOk);
  Vector6d w;
  w << Eigen::Vector3d::Constant(1.0 / (s_p * s_p)), Eigen::Vector3d::Constant(1.0 / (s_r * s_r));
  EXPECT_TRUE(testing::CompareMatrices(out.W, Matrix6d(w.asDiagonal()), 1e-9 * w.maxCoeff()));
  const Eigen::Vector2d kp = DoubleIntegratorLqr::ScalarGain(w(0) / r, dt);
  const Eigen::Vector2d kr = DoubleIntegratorLqr::ScalarGain(w(3) / r, dt);
  Vector6d expected;
  expected << -kp(0) * dp, -kr(0) * dr;
  EXPECT_TRUE(testing::CompareMatrices(out.a_d, expected, kTol * 1e3));
  // tighter variance, stronger correction
  EXPECT_GT(kp(0), kr(0));
  // velocity is damped
  in.X_WE.p -= dp;
  in.X_WE.q = q;
  in.V_WE << 0.1, 0.0, 0.0, 0.0, 0.0, 0.0;
  ASSERT_EQ(reg.Step(in, &out), core::Status::kOk);
  EXPECT_NEAR(out.a_d(0), -kp(1) * 0.1, kTol * 1e3);
}

TEST(PoseRegulatorTest, BadInputsGiveAStatusAndZeroOutput) {
  PoseRegulator not_reset;
  PoseRegulatorOutput out;
  EXPECT_EQ(not_reset.Step(PoseRegulatorInput{}, &out), core::Status::kNotReset);
  PoseRegulator reg(0.01, 1e-3);
  PoseRegulatorInput in = IsotropicInput(core::Quat4(1, 0, 0, 0), 0.01, 0.1);
  in.Sigma(0, 0) = -1.0;
  in.X_WE.p.x() += 0.1;
  EXPECT_EQ(reg.Step(in, &out), core::Status::kNotPositiveDefinite);
  EXPECT_TRUE(out.a_d.isZero(0.0));
  in.Sigma(0, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(reg.Step(in, &out), core::Status::kNotFinite);
  EXPECT_THROW(PoseRegulator(0.0, 1.0), std::invalid_argument);
}

// The gains are reused while mu and Sigma repeat (pose_regulator.hpp): every step must give the
// bits a fresh regulator gives for that input alone, whatever came before it (a new Sigma under
// the same mu, a failed step, the measured pose moving).
TEST(PoseRegulatorTest, RepeatedTargetsGiveTheBitsOfAFreshRegulator) {
  std::mt19937 rng(7);
  const double dt = 0.001, r = 1e-3;
  const core::Quat4 q = synthetic::RandomUnitQuat(rng);
  const PoseRegulatorInput a = IsotropicInput(q, 0.02, 0.1);
  PoseRegulatorInput a_moved = a, a_wider = a, b = IsotropicInput(q, 0.01, 0.3), bad = a;
  a_moved.X_WE.p += Eigen::Vector3d(0.01, -0.02, 0.005);
  a_moved.V_WE << 0.1, 0.0, -0.05, 0.2, 0.0, 0.1;
  a_wider.Sigma(0, 0) *= 4.0;  // the same mean, another covariance
  b.mu(0) += 0.05;
  bad.Sigma(1, 1) = -1.0;
  PoseRegulator reg(dt, r);
  const std::vector<const PoseRegulatorInput*> sequence = {
      &a, &a_moved, &a_wider, &a_moved, &b, &a, &bad, &a_moved, &a_moved, &a_wider};
  for (std::size_t i = 0; i < sequence.size(); ++i) {
    PoseRegulatorOutput out, fresh_out;
    PoseRegulator fresh(dt, r);
    const core::Status status = reg.Step(*sequence[i], &out);
    ASSERT_EQ(status, fresh.Step(*sequence[i], &fresh_out)) << "step " << i;
    if (status != core::Status::kOk) continue;
    EXPECT_TRUE(out.W == fresh_out.W) << "step " << i;
    EXPECT_TRUE(out.K == fresh_out.K) << "step " << i;
    EXPECT_TRUE(out.a_d == fresh_out.a_d) << "step " << i;
    EXPECT_TRUE(out.error == fresh_out.error) << "step " << i;
  }
  // and the covariance matters: the wider one gives a weaker position gain
  PoseRegulatorOutput narrow, wide;
  ASSERT_EQ(reg.Step(a, &narrow), core::Status::kOk);
  ASSERT_EQ(reg.Step(a_wider, &wide), core::Status::kOk);
  EXPECT_LT(wide.K(0, 0), narrow.K(0, 0));
}

}  // namespace
}  // namespace teleassist::control
