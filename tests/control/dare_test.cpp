#include "teleassist/control/dare.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>

#include "synthetic_arm.hpp"
#include "teleassist/control/double_integrator.hpp"
#include "teleassist/control/finite_horizon_lqt.hpp"
#include "testing.hpp"

namespace teleassist::control {
namespace {

using ::testing::HasSubstr;

constexpr double kResidualTol = 1e-10;  // the brief's relative DARE residual
constexpr double kGainTol = 1e-10;      // round-off on O(1) gains

TEST(DareTest, DiscreteDoubleIntegratorHandDerivedGain) {
  // Q = diag(64, 0), R = 1, Δt = 1: σ = ρh⁴/4 = 16 puts both closed-loop poles at z = 2√2 − 3, so
  // d = 1 − z = 4 − 2√2 and K = [d², (4d − d²)/2] = [24 − 16√2, 4√2 − 4]
  // (double_integrator_lqr.hpp).
  const DoubleIntegrator sys = MakeDoubleIntegrator(1, 1.0);
  const Eigen::Matrix2d Q(Eigen::Vector2d(64.0, 0.0).asDiagonal());
  const Eigen::Matrix<double, 1, 1> R = Eigen::Matrix<double, 1, 1>::Identity();
  const DareResult result = SolveDare(sys.A, sys.B, Q, R);
  const Eigen::RowVector2d expected(24.0 - 16.0 * std::sqrt(2.0), 4.0 * std::sqrt(2.0) - 4.0);
  EXPECT_TRUE(testing::CompareMatrices(result.K, expected, kGainTol));
  EXPECT_LT(result.residual, kResidualTol);
  EXPECT_NEAR(result.spectral_radius, 3.0 - 2.0 * std::sqrt(2.0), 1e-6);  // double pole: √eps
}

TEST(DareTest, SmallStepApproachesContinuousGain) {
  // With Q = Δt·Q_c, R = Δt·R_c the sampled cost approximates ∫ xᵀQ_c x + uᵀR_c u dt, and the
  // discrete gain tends to the continuous one with an O(Δt) gap. For ẍ = u, R_c = 1:
  // Q_c = I gives K = [1, √3] (Drake's test case), Q_c = diag(1, 0) gives K = [1, √2]
  // (P = [[√2, 1], [1, √2]] solves the continuous ARE).
  const double dt = 1e-4;
  constexpr double kFirstOrder = 10 * 1e-4;  // O(Δt) discretisation gap with a margin of 10
  const DoubleIntegrator sys = MakeDoubleIntegrator(1, dt);
  const Eigen::Matrix<double, 1, 1> R = Eigen::Matrix<double, 1, 1>::Constant(dt);
  const DareResult full = SolveDare(sys.A, sys.B, dt * Eigen::Matrix2d::Identity(), R);
  EXPECT_TRUE(
      testing::CompareMatrices(full.K, Eigen::RowVector2d(1.0, std::sqrt(3.0)), kFirstOrder));
  EXPECT_LT(full.residual, kResidualTol);
  const Eigen::Matrix2d Q(Eigen::Vector2d(dt, 0.0).asDiagonal());
  const DareResult position = SolveDare(sys.A, sys.B, Q, R);
  EXPECT_TRUE(
      testing::CompareMatrices(position.K, Eigen::RowVector2d(1.0, std::sqrt(2.0)), kFirstOrder));
  EXPECT_LT(position.residual, kResidualTol);
  EXPECT_LT(position.spectral_radius, 1.0);
}

TEST(DareTest, EqualsLimitOfFiniteHorizonRecursion) {
  // a long finite horizon with a constant reference at 0: the first gain converges to the DARE's
  const int n = 3;
  const double dt = 0.05, r = 0.01;
  std::mt19937 rng(17);
  const Eigen::MatrixXd W = synthetic::RandomSpd(n, rng, 0.5);
  FiniteHorizonLqt lqt(2000, n, dt, r);
  for (int t = 0; t < lqt.horizon(); ++t) {
    lqt.SetReferencePrecision(t, Eigen::VectorXd::Zero(n), W);
  }
  lqt.Solve();
  const DoubleIntegrator sys = MakeDoubleIntegrator(n, dt);
  Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  Q.topLeftCorner(n, n) = W;
  const DareResult result = SolveDare(sys.A, sys.B, Q, r * Eigen::MatrixXd::Identity(n, n));
  EXPECT_TRUE(testing::CompareMatrices(lqt.gain(0), result.K, 1e-8 * result.K.norm()));
  EXPECT_LT(result.residual, kResidualTol);
}

TEST(DareTest, RandomSystemsHaveSmallResidual) {
  std::mt19937 rng(23);
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 2 + trial % 5, m = 1 + trial % 3;
    const Eigen::MatrixXd A = synthetic::RandomMatrix(n, n, rng);
    const Eigen::MatrixXd B = synthetic::RandomMatrix(n, m, rng);
    const Eigen::MatrixXd Q = synthetic::RandomSpd(n, rng);
    const Eigen::MatrixXd R = synthetic::RandomSpd(m, rng);
    const DareResult result = SolveDare(A, B, Q, R);
    EXPECT_LT(result.residual, kResidualTol) << "trial " << trial;
    EXPECT_LT(result.spectral_radius, 1.0) << "trial " << trial;
    EXPECT_LT(DareResidual(A, B, Q, R, result.X), kResidualTol);
    // X is symmetric positive semi-definite
    EXPECT_TRUE(testing::CompareMatrices(result.X, result.X.transpose(), 0.0));
    EXPECT_GE(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(result.X).eigenvalues().minCoeff(),
              -1e-12 * result.X.norm());
  }
}

TEST(DareTest, ErrorsNameTheProblem) {
  const DoubleIntegrator sys = MakeDoubleIntegrator(1, 0.1);
  const Eigen::Matrix<double, 1, 1> R = Eigen::Matrix<double, 1, 1>::Identity();
  // (A, Q) not detectable: Q = 0 on an unstable plant
  try {
    SolveDare(sys.A, sys.B, Eigen::Matrix2d::Zero(), R);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("SolveDare(): "));
    EXPECT_THAT(e.what(), HasSubstr("(A, Q) detectable?"));
  }
  // (A, B) not stabilisable: an unstable mode B does not reach
  try {
    const Eigen::Matrix2d A(Eigen::Vector2d(2.0, 0.5).asDiagonal());
    SolveDare(A, Eigen::Vector2d(0.0, 1.0), Eigen::Matrix2d::Identity(), R);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("is (A, B) stabilisable"));
  }
  try {
    SolveDare(sys.A, sys.B, Eigen::Matrix2d::Identity(), -R);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("SolveDare(): R is not positive definite"));
  }
  try {
    SolveDare(sys.A, sys.B, Eigen::Matrix3d::Identity(), R);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("SolveDare(): Q is 3x3, expected 2x2"));
  }
}

}  // namespace
}  // namespace teleassist::control
