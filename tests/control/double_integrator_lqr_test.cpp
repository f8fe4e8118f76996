#include "teleassist/control/double_integrator_lqr.hpp"

#include <gtest/gtest.h>

#include <random>

#include "synthetic_arm.hpp"
#include "teleassist/control/dare.hpp"
#include "teleassist/control/double_integrator.hpp"
#include "testing.hpp"

namespace teleassist::control {
namespace {

// closed form vs doubling: both accurate to round-off relative to the gain's size
constexpr double kRelTol = 1e-8;

TEST(DoubleIntegratorLqrTest, ScalarClosedFormMatchesDare) {
  // σ = ρΔt⁴/4 from 1e-12 (1 kHz, loose) to 1e4 (nearly dead-beat), both sides of σ = 16
  for (double dt : {1e-3, 1e-2, 0.1, 1.0}) {
    for (double rho : {1e-2, 1.0, 1e2, 1e4, 1e6, 1e8}) {
      const double sigma = 0.25 * rho * dt * dt * dt * dt;
      if (sigma < 1e-13 || sigma > 1e5) continue;
      const DoubleIntegrator s = MakeDoubleIntegrator(1, dt);
      const Eigen::Matrix2d Q(Eigen::Vector2d(rho, 0.0).asDiagonal());
      const DareResult dare = SolveDare(s.A, s.B, Q, Eigen::Matrix<double, 1, 1>::Identity());
      const Eigen::Vector2d k = DoubleIntegratorLqr::ScalarGain(rho, dt);
      EXPECT_TRUE(testing::CompareMatrices(k.transpose(), dare.K, kRelTol * dare.K.norm()))
          << "dt " << dt << " rho " << rho;
    }
  }
  EXPECT_TRUE(DoubleIntegratorLqr::ScalarGain(0.0, 0.01).isZero(0.0));
}

TEST(DoubleIntegratorLqrTest, DecoupledGainMatchesGeneralSolver) {
  std::mt19937 rng(29);
  const int n = 6;
  const double dt = 0.01, r = 0.02;
  DoubleIntegratorLqr lqr(n, dt, r);
  const DoubleIntegrator sys = MakeDoubleIntegrator(n, dt);
  for (int trial = 0; trial < 5; ++trial) {
    // a full (coupled position/rotation) precision, as a pose Gaussian's tangent precision is
    const Eigen::MatrixXd W = 100.0 * synthetic::RandomSpd(n, rng, 0.05);
    ASSERT_EQ(lqr.Update(W), core::Status::kOk);
    Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(2 * n, 2 * n);
    Q.topLeftCorner(n, n) = W;
    const DareResult dare = SolveDare(sys.A, sys.B, Q, r * Eigen::MatrixXd::Identity(n, n));
    EXPECT_TRUE(testing::CompareMatrices(lqr.gain(), dare.K, kRelTol * dare.K.norm()));
  }
}

TEST(DoubleIntegratorLqrTest, StatusOnBadWeights) {
  DoubleIntegratorLqr lqr(2, 0.01, 1.0);
  EXPECT_EQ(lqr.Update(Eigen::Matrix3d::Identity()), core::Status::kSizeMismatch);
  EXPECT_EQ(lqr.Update(Eigen::Matrix2d(Eigen::Vector2d(1.0, -1.0).asDiagonal())),
            core::Status::kNotPositiveDefinite);
  EXPECT_TRUE(lqr.gain().isZero(0.0));
  Eigen::Matrix2d W = Eigen::Matrix2d::Identity();
  W(0, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(lqr.Update(W), core::Status::kNotFinite);
  // a zero-weight direction gets zero gain, the other its scalar gain
  ASSERT_EQ(lqr.Update(Eigen::Matrix2d(Eigen::Vector2d(0.0, 4.0).asDiagonal())), core::Status::kOk);
  const Eigen::Vector2d k = DoubleIntegratorLqr::ScalarGain(4.0, 0.01);
  EXPECT_NEAR(lqr.gain()(0, 0), 0.0, 1e-12);
  EXPECT_NEAR(lqr.gain()(1, 1), k(0), 1e-12);
  EXPECT_NEAR(lqr.gain()(1, 3), k(1), 1e-12);
  DoubleIntegratorLqr not_reset;
  EXPECT_EQ(not_reset.Update(W), core::Status::kNotReset);
}

}  // namespace
}  // namespace teleassist::control
