#include "teleassist/gauss/gaussian.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "random_spd.hpp"
#include "teleassist/gauss/logsumexp.hpp"
#include "testing.hpp"

namespace teleassist::gauss {
namespace {

constexpr double kTol = 1e-12;  // a few Cholesky solves of well-conditioned small matrices

/// M Mᵀ + d I (the shared helper with scale d, floor 1).
Eigen::MatrixXd RandomSpd(int d, std::mt19937& rng) { return test::RandomSpd(d, d, rng, 1.0); }

Eigen::VectorXd RandomVector(int d, std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::VectorXd v(d);
  for (int k = 0; k < d; ++k) v(k) = n(rng);
  return v;
}

TEST(GaussianTest, LogDensityMatchesClosedForm) {
  // 1-D: −½ log 2πσ² − (x − μ)²/2σ²
  const Gaussian g1(Eigen::VectorXd::Constant(1, 0.5), Eigen::MatrixXd::Constant(1, 1, 4.0));
  const double x = 1.7;
  const double expected = -0.5 * std::log(2 * std::numbers::pi * 4.0) - (x - 0.5) * (x - 0.5) / 8.0;
  EXPECT_NEAR(g1.LogDensity(Eigen::VectorXd::Constant(1, x)), expected, kTol);

  // D-D: against the dense formula with an LU-free determinant of a known matrix
  std::mt19937 rng(3);
  const int d = 5;
  const Eigen::MatrixXd S = RandomSpd(d, rng);
  const Eigen::VectorXd mu = RandomVector(d, rng), y = RandomVector(d, rng);
  const Gaussian g(mu, S);
  const Eigen::VectorXd r = y - mu;
  const double quad = r.dot(S.ldlt().solve(r));
  const double logdet = std::log(S.determinant());
  EXPECT_NEAR(g.log_det(), logdet, kTol * d);
  EXPECT_NEAR(g.LogDensity(y), -0.5 * (d * std::log(2 * std::numbers::pi) + logdet + quad),
              1e-11);  // 5-D quadratic form of order 1e1, relative round-off 1e-12
}

TEST(GaussianTest, ProductOfOneDimensionalGaussians) {
  // N(1, 2) · N(4, 3): σ² = 2·3/5, μ = (1·3 + 4·2)/5
  const Gaussian a(Eigen::VectorXd::Constant(1, 1.0), Eigen::MatrixXd::Constant(1, 1, 2.0));
  const Gaussian b(Eigen::VectorXd::Constant(1, 4.0), Eigen::MatrixXd::Constant(1, 1, 3.0));
  const Gaussian p = Product({a, b});
  EXPECT_NEAR(p.covariance()(0, 0), 6.0 / 5.0, kTol);
  EXPECT_NEAR(p.mean()(0), 11.0 / 5.0, kTol);
  // three factors: precisions add
  const Gaussian c(Eigen::VectorXd::Constant(1, -2.0), Eigen::MatrixXd::Constant(1, 1, 0.5));
  const Gaussian q = Product({a, b, c});
  const double prec = 1 / 2.0 + 1 / 3.0 + 2.0;
  EXPECT_NEAR(q.covariance()(0, 0), 1.0 / prec, kTol);
  EXPECT_NEAR(q.mean()(0), (1.0 / 2.0 + 4.0 / 3.0 - 2.0 * 2.0) / prec, kTol);
}

TEST(GaussianTest, ProductOfIdenticalGaussiansHalvesCovariance) {
  std::mt19937 rng(5);
  const int d = 6;
  const Gaussian g(RandomVector(d, rng), RandomSpd(d, rng));
  const Gaussian p = Product({g, g});
  EXPECT_TRUE(testing::CompareMatrices(p.covariance(), 0.5 * g.covariance(), kTol * 10));
  EXPECT_TRUE(testing::CompareMatrices(p.mean(), g.mean(), kTol * 10));
  EXPECT_TRUE(testing::CompareMatrices(p.covariance(), p.covariance().transpose(), 0.0));
}

TEST(GaussianTest, ConditionTwoDimensionalClosedForm) {
  // [x; y] ~ N([1; 2], [[4, 1.2], [1.2, 1]]): y | x ~ N(2 + 1.2/4 (x − 1), 1 − 1.2²/4)
  Eigen::Vector2d mu(1.0, 2.0);
  Eigen::Matrix2d S;
  S << 4.0, 1.2, 1.2, 1.0;
  const Gaussian g(mu, S);
  const Gaussian c = Condition(g, 1, Eigen::VectorXd::Constant(1, 3.0));
  EXPECT_NEAR(c.mean()(0), 2.0 + 0.3 * 2.0, kTol);
  EXPECT_NEAR(c.covariance()(0, 0), 1.0 - 1.44 / 4.0, kTol);
}

TEST(GaussianTest, ConditionMatchesPrecisionForm) {
  // the conditional covariance is the inverse of the output block of the precision
  std::mt19937 rng(9);
  const int d = 7, in = 3;
  const Gaussian g(RandomVector(d, rng), RandomSpd(d, rng));
  const Eigen::VectorXd x = RandomVector(in, rng);
  const Gaussian c = Condition(g, in, x);
  const Eigen::MatrixXd Lambda = g.Precision();
  const Eigen::MatrixXd Loo = Lambda.bottomRightCorner(d - in, d - in);
  const Eigen::MatrixXd cov = Loo.llt().solve(Eigen::MatrixXd::Identity(d - in, d - in));
  const Eigen::VectorXd mean =
      g.mean().tail(d - in) -
      Loo.llt().solve(Lambda.bottomLeftCorner(d - in, in) * (x - g.mean().head(in)));
  EXPECT_TRUE(testing::CompareMatrices(c.covariance(), cov, 1e-12));
  EXPECT_TRUE(testing::CompareMatrices(c.mean(), mean, 1e-12));
}

TEST(GaussianTest, LinearTransform) {
  std::mt19937 rng(13);
  const int d = 4;
  const Gaussian g(RandomVector(d, rng), RandomSpd(d, rng));
  Eigen::MatrixXd A = RandomSpd(d, rng);
  const Eigen::VectorXd b = RandomVector(d, rng);
  const Gaussian t = LinearTransform(g, A, b);
  EXPECT_TRUE(testing::CompareMatrices(t.mean(), A * g.mean() + b, 1e-12));
  EXPECT_TRUE(testing::CompareMatrices(t.covariance(), A * g.covariance() * A.transpose(), 1e-10));
  // log-density is invariant up to the Jacobian log|det A|
  const Eigen::VectorXd x = RandomVector(d, rng);
  EXPECT_NEAR(t.LogDensity(A * x + b), g.LogDensity(x) - std::log(std::abs(A.determinant())),
              1e-10);  // 4-D products of entries of order 10
}

TEST(GaussianTest, ErrorsNameTheProblem) {
  Eigen::Matrix2d bad;
  bad << 1.0, 2.0, 2.0, 1.0;  // eigenvalues 3 and −1
  const Eigen::Vector2d m = Eigen::Vector2d::Zero();
  try {
    Product({Eigen::VectorXd(m), Eigen::VectorXd(m)},
            {Eigen::MatrixXd(Eigen::Matrix2d::Identity()), Eigen::MatrixXd(bad)});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "Product(): factor 2 covariance is not positive definite");
  }
  try {
    Gaussian(Eigen::VectorXd::Zero(3), Eigen::MatrixXd::Identity(2, 2));
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "Gaussian() covariance is 2x2, expected 3x3 to match the mean");
  }
  const Gaussian g(m, Eigen::Matrix2d::Identity());
  try {
    g.LogDensity(Eigen::VectorXd::Zero(3));
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "Gaussian::LogDensity(): x has 3 entries, expected 2");
  }
  try {
    Condition(g, 2, Eigen::VectorXd::Zero(2));
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "Condition(): input_dim is 2, expected 1..1 for a 2-D Gaussian");
  }
  Eigen::Matrix2d nan_cov = Eigen::Matrix2d::Identity();
  nan_cov(0, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(Gaussian(m, nan_cov), std::invalid_argument);
  EXPECT_THROW(Product(std::vector<Gaussian>{}), std::invalid_argument);
}

TEST(LogSumExpTest, StableAndExact) {
  Eigen::Vector3d v(-1402.0, -1403.0, -1500.0);
  const double expected = -1402.0 + std::log1p(std::exp(-1.0) + std::exp(-98.0));
  EXPECT_NEAR(LogSumExp(v), expected, 1e-12);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(LogSumExp(Eigen::Vector2d(-kInf, -kInf)), -kInf);
  EXPECT_EQ(LogSumExp(Eigen::VectorXd()), -kInf);
  EXPECT_NEAR(LogAddExp(std::log(2.0), std::log(3.0)), std::log(5.0), 1e-15);
  EXPECT_EQ(LogAddExp(-kInf, 1.5), 1.5);
  Eigen::VectorXd w = v;
  NormalizeLogWeights(w);
  EXPECT_NEAR(w.sum(), 1.0, 1e-15);
  EXPECT_NEAR(w(0) / w(1), std::exp(1.0), 1e-12);
}

}  // namespace
}  // namespace teleassist::gauss
