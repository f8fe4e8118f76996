#include "teleassist/control/finite_horizon_lqt.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <random>

#include "synthetic_arm.hpp"
#include "testing.hpp"

namespace teleassist::control {
namespace {

using synthetic::RandomMatrix;
using synthetic::RandomSpd;
using ::testing::HasSubstr;

// Batch vs recursion: both are exact, differing by round-off amplified by the condition number of
// the stacked normal equations (~1e6 here).
constexpr double kBatchRelTol = 1e-9;
// A constant-velocity reference is reproduced with zero input; only round-off remains.
constexpr double kExactTol = 1e-11;

// The same problem as one least-squares solve over the stacked trajectory:
// x = S_x x0 + S_u u, minimise (x − μ̄)ᵀ Q̄ (x − μ̄) + uᵀ R̄ u.
Eigen::VectorXd BatchInputs(const FiniteHorizonLqt& lqt, const Eigen::VectorXd& x0) {
  const int n = lqt.dim(), n2 = 2 * n, T = lqt.horizon();
  const Eigen::MatrixXd& A = lqt.system().A;
  const Eigen::MatrixXd& B = lqt.system().B;
  Eigen::MatrixXd Sx = Eigen::MatrixXd::Zero(n2 * T, n2);
  Eigen::MatrixXd Su = Eigen::MatrixXd::Zero(n2 * T, n * (T - 1));
  Eigen::MatrixXd Apow = Eigen::MatrixXd::Identity(n2, n2);
  for (int t = 0; t < T; ++t) {
    Sx.block(n2 * t, 0, n2, n2) = Apow;
    Apow = A * Apow;
  }
  for (int t = 1; t < T; ++t) {
    for (int s = 0; s < t; ++s) {
      Eigen::MatrixXd Ap = Eigen::MatrixXd::Identity(n2, n2);
      for (int i = 0; i < t - 1 - s; ++i) Ap = A * Ap;
      Su.block(n2 * t, n * s, n2, n) = Ap * B;
    }
  }
  Eigen::MatrixXd Qbar = Eigen::MatrixXd::Zero(n2 * T, n2 * T);
  Eigen::VectorXd mubar = Eigen::VectorXd::Zero(n2 * T);
  for (int t = 0; t < T; ++t) {
    Qbar.block(n2 * t, n2 * t, n, n) = lqt.precision(t);
    mubar.segment(n2 * t, n) = lqt.mean(t);
  }
  const Eigen::MatrixXd H =
      Su.transpose() * Qbar * Su + lqt.r() * Eigen::MatrixXd::Identity(n * (T - 1), n * (T - 1));
  const Eigen::VectorXd g = Su.transpose() * Qbar * (mubar - Sx * x0);
  return H.ldlt().solve(g);
}

void MatchesBatchLeastSquares(int n) {
  std::mt19937 rng(3);
  const int T = 40;
  const double dt = 0.05, r = 1e-3;
  FiniteHorizonLqt lqt(T, n, dt, r);
  for (int t = 0; t < T; ++t) {
    // a moving reference with a precision that changes every step (stepwise, as in Eq. 11)
    const Eigen::VectorXd mu = RandomMatrix(n, 1, rng);
    const Eigen::MatrixXd Sigma = RandomSpd(n, rng, 0.01);
    lqt.SetReference(t, mu, Sigma);
    // the stored precision is Σ⁻¹
    EXPECT_TRUE(
        testing::CompareMatrices(lqt.precision(t) * Sigma, Eigen::MatrixXd::Identity(n, n), 1e-10));
  }
  lqt.Solve();
  const Eigen::VectorXd x0 = RandomMatrix(2 * n, 1, rng);
  Eigen::MatrixXd states, inputs;
  lqt.Rollout(x0, &states, &inputs);
  const Eigen::VectorXd u_batch = BatchInputs(lqt, x0);
  const Eigen::Map<const Eigen::VectorXd> u_rec(inputs.data(), n * (T - 1));
  const double scale = u_batch.cwiseAbs().maxCoeff();
  EXPECT_TRUE(testing::CompareMatrices(u_rec, u_batch, kBatchRelTol * scale));
  EXPECT_TRUE(inputs.col(T - 1).isZero(0.0));  // the last input acts on no cost
  // the recursion's rollout is optimal: perturbing any input raises the cost
  const double best = lqt.Cost(states, inputs);
  Eigen::MatrixXd other_states, other_inputs = inputs;
  other_inputs(n - 1, 5) += 1e-3;
  other_states = states;
  for (int t = 0; t + 1 < T; ++t) {
    other_states.col(t + 1) =
        lqt.system().A * other_states.col(t) + lqt.system().B * other_inputs.col(t);
  }
  EXPECT_GT(lqt.Cost(other_states, other_inputs), best);
}

// Every path of Solve(): the fixed-size recursion (n = 1, 2, 3, 6; odd n pads its packed columns)
// and the dynamic one (n = 4).
TEST(FiniteHorizonLqtTest, MatchesBatchLeastSquares) {
  for (const int n : {1, 2, 3, 4, 6}) {
    SCOPED_TRACE("n = " + std::to_string(n));
    MatchesBatchLeastSquares(n);
  }
}

TEST(FiniteHorizonLqtTest, ReachableReferenceIsTrackedWithZeroError) {
  // μ_t = μ_0 + v·t·Δt from x_0 = [μ_0; v]: the plant follows with u = 0 at zero cost. An Euler
  // (continuous-time) affine term would not reproduce it.
  const int n = 6, T = 200;
  const double dt = 0.01;
  FiniteHorizonLqt lqt(T, n, dt, 1e-2);
  Eigen::VectorXd mu0(n), v(n);
  mu0 << 0.5, -0.2, 0.9, 0.1, 0.0, -0.3;
  v << 0.1, 0.2, -0.05, 0.3, -0.2, 0.0;
  const Eigen::MatrixXd Sigma = 1e-4 * Eigen::MatrixXd::Identity(n, n);
  for (int t = 0; t < T; ++t) lqt.SetReference(t, mu0 + v * (t * dt), Sigma);
  lqt.Solve();
  Eigen::VectorXd x0(2 * n);
  x0 << mu0, v;
  Eigen::MatrixXd states, inputs;
  lqt.Rollout(x0, &states, &inputs);
  double worst = 0.0;
  for (int t = 0; t < T; ++t) {
    worst = std::max(worst, (states.col(t).head(n) - (mu0 + v * (t * dt))).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, kExactTol);
  EXPECT_LT(inputs.cwiseAbs().maxCoeff(), kExactTol / (dt * dt));
}

TEST(FiniteHorizonLqtTest, PrecisionAndCovarianceAgreeAndResolveReusesBuffers) {
  std::mt19937 rng(5);
  const int n = 2, T = 30;
  FiniteHorizonLqt a(T, n, 0.1, 0.5), b(T, n, 0.1, 0.5);
  for (int t = 0; t < T; ++t) {
    const Eigen::VectorXd mu = RandomMatrix(n, 1, rng);
    const Eigen::MatrixXd Sigma = RandomSpd(n, rng, 0.05);
    a.SetReference(t, mu, Sigma);
    b.SetReferencePrecision(t, mu, Sigma.llt().solve(Eigen::MatrixXd::Identity(n, n)));
  }
  a.Solve();
  b.Solve();
  const double* storage = a.gain(0).data();
  for (int t = 0; t < T; ++t) {
    EXPECT_TRUE(testing::CompareMatrices(a.gain(t), b.gain(t), 1e-9));
    EXPECT_TRUE(testing::CompareMatrices(a.feedforward(t), b.feedforward(t), 1e-9));
  }
  // a re-plan writes into the same storage
  a.Solve();
  EXPECT_EQ(a.gain(0).data(), storage);
}

TEST(FiniteHorizonLqtTest, BadArgumentsNameTheProblem) {
  FiniteHorizonLqt lqt(10, 2, 0.1, 1.0);
  const Eigen::Vector2d mu(0.0, 0.0);
  try {
    lqt.SetReference(3, mu, Eigen::Matrix2d(Eigen::Vector2d(1.0, -1.0).asDiagonal()));
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("step 3: covariance is not positive definite"));
  }
  try {
    lqt.SetReference(0, Eigen::Vector3d::Zero(), Eigen::Matrix2d::Identity());
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("FiniteHorizonLqt::SetReference(): mu is 3x1, expected 2x1"));
  }
  try {
    lqt.SetReference(10, mu, Eigen::Matrix2d::Identity());
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("step 10 outside the horizon [0, 10)"));
  }
  EXPECT_THROW(FiniteHorizonLqt(1, 2, 0.1, 1.0), std::invalid_argument);
  try {
    FiniteHorizonLqt(10, 2, 0.1, 0.0);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("r must be positive and finite"));
  }
}

}  // namespace
}  // namespace teleassist::control
