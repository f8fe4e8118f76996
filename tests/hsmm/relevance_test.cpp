// Frame relevance (relevance.hpp) and the relevance-weighted product of GMR (gmr.hpp,
// GmrOptions::weighting): hand-computed weights, and the weighted product against the formula
// Σ̂ = (Σ_j w_j Σ_j⁻¹)⁻¹, μ̂ = Σ̂ Σ_j w_j Σ_j⁻¹ μ_j written out with explicit precisions.

#include "teleassist/hsmm/relevance.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "random_model.hpp"
#include "teleassist/gauss/gaussian.hpp"
#include "teleassist/hsmm/adapt.hpp"
#include "teleassist/hsmm/gmr.hpp"
#include "testing.hpp"

namespace teleassist::hsmm {
namespace {

using teleassist::testing::CompareMatrices;

constexpr double kWeightTol = 1e-15;  // a handful of divisions of numbers of order one
constexpr double kTol = 1e-10;        // Cholesky solves on 7-D blocks (as gmr_test.cpp)

/// A model of K states and P frames whose state i in frame j has the output position block
/// diag(v_ij / 3) (trace v_ij); only the covariances are filled, which is all FrameRelevance reads.
TpHsmm SpreadModel(const std::vector<std::vector<double>>& v, int din = 7, int dout = 7) {
  TpHsmm m;
  m.num_states = static_cast<int>(v.size());
  m.num_frames = static_cast<int>(v.front().size());
  m.input_dim = din;
  m.dim = din + dout;
  m.sigma.assign(m.num_frames, std::vector<Eigen::MatrixXd>(m.num_states));
  for (int i = 0; i < m.num_states; ++i) {
    for (int j = 0; j < m.num_frames; ++j) {
      Eigen::MatrixXd S = Eigen::MatrixXd::Identity(m.dim, m.dim);
      // input and quaternion entries large, so that a weight reading them would show
      S *= 50.0;
      const int n = std::min(3, dout);
      S.block(din, din, n, n) = (v[i][j] / 3.0) * Eigen::MatrixXd::Identity(n, n);
      m.sigma[j][i] = S;
    }
  }
  return m;
}

// Hand computation, w_ij = (1/v_ij) / Σ_l (1/v_il):
//   v = (1, 3):    1/v = (1, 1/3), sum 4/3       -> w = (3/4, 1/4) = (0.75, 0.25)
//   v = (2, 2):    1/v = (1/2, 1/2), sum 1       -> w = (1/2, 1/2)
//   v = (1, 2, 4): 1/v = (1, 1/2, 1/4), sum 7/4  -> w = (4/7, 2/7, 1/7)
//   one frame:     w = 1
TEST(FrameRelevanceTest, HandComputedWeights) {
  const Eigen::MatrixXd two = FrameRelevance(SpreadModel({{1.0, 3.0}, {2.0, 2.0}}));
  ASSERT_EQ(two.rows(), 2);
  ASSERT_EQ(two.cols(), 2);
  EXPECT_TRUE(CompareMatrices(two.row(0), Eigen::RowVector2d(0.75, 0.25), kWeightTol));
  EXPECT_TRUE(CompareMatrices(two.row(1), Eigen::RowVector2d(0.5, 0.5), kWeightTol));
  const Eigen::MatrixXd three = FrameRelevance(SpreadModel({{1.0, 2.0, 4.0}}));
  EXPECT_TRUE(
      CompareMatrices(three, Eigen::RowVector3d(4.0 / 7.0, 2.0 / 7.0, 1.0 / 7.0), kWeightTol));
  const Eigen::MatrixXd one = FrameRelevance(SpreadModel({{0.3}, {7.0}}));
  EXPECT_TRUE(CompareMatrices(one, Eigen::Vector2d(1.0, 1.0), 0.0));
}

// Only the trace of the position block counts: its off-diagonal entries do not, nor does its
// split between axes, nor the rest of the covariance.
TEST(FrameRelevanceTest, OnlyThePositionTraceCounts) {
  TpHsmm m = SpreadModel({{1.0, 3.0}});
  // frame 1: trace still 1, split 0.6/0.3/0.1 with correlations; frame 2: trace 3 on one axis
  Eigen::Matrix3d P1;
  P1 << 0.6, 0.1, -0.05, 0.1, 0.3, 0.02, -0.05, 0.02, 0.1;
  m.sigma[0][0].block<3, 3>(7, 7) = P1;
  m.sigma[1][0].block<3, 3>(7, 7) = Eigen::Vector3d(2.9, 0.05, 0.05).asDiagonal();
  m.sigma[1][0].block<4, 4>(10, 10) *= 1e3;   // quaternion spread is not counted
  m.sigma[0][0].topLeftCorner(7, 7) *= 1e-3;  // nor the input's
  EXPECT_TRUE(CompareMatrices(FrameRelevance(m), Eigen::RowVector2d(0.75, 0.25), kWeightTol));
}

TEST(FrameRelevanceTest, EqualWeightsWhenThereIsNoPositionOrNoPositiveSpread) {
  // fewer than 3 output entries: 1/P whatever the spreads
  const Eigen::MatrixXd small = FrameRelevance(SpreadModel({{1.0, 3.0}, {1.0, 9.0}}, 7, 2));
  EXPECT_TRUE(CompareMatrices(small, Eigen::MatrixXd::Constant(2, 2, 0.5), 0.0));
  // a state with a zero or non-finite spread in some frame: 1/P for that state only
  TpHsmm m = SpreadModel({{1.0, 3.0, 4.0}, {1.0, 2.0, 4.0}, {1.0, 2.0, 4.0}});
  m.sigma[2][1].block<3, 3>(7, 7).setZero();
  m.sigma[0][2](7, 7) = std::numeric_limits<double>::infinity();
  const Eigen::MatrixXd w = FrameRelevance(m);
  // state 0: 1/v = (1, 1/3, 1/4), sum 19/12 -> (12/19, 4/19, 3/19)
  EXPECT_TRUE(CompareMatrices(w.row(0), Eigen::RowVector3d(12.0, 4.0, 3.0) / 19.0, kWeightTol));
  EXPECT_TRUE(CompareMatrices(w.row(1), Eigen::RowVector3d::Constant(1.0 / 3.0), 0.0));
  EXPECT_TRUE(CompareMatrices(w.row(2), Eigen::RowVector3d::Constant(1.0 / 3.0), 0.0));
}

// ------------------------------------------------------------------------------------------------
// the weighted product in GMR

/// One state, P frames, no input-output correlation (Σ^OI = 0): each frame's conditional is its
/// adapted output marginal N(μ_j, Σ_j) whatever the input, so GMR's result is the product of the
/// marginals, weighted or not. The output position block of frame j is scaled to trace v[j].
struct UncorrelatedCase {
  TpHsmm model;
  explicit UncorrelatedCase(const std::vector<double>& v, unsigned seed) {
    std::mt19937 rng(seed);
    const int P = static_cast<int>(v.size());
    model = test::RandomModel(1, P, 7, rng);
    for (int j = 0; j < P; ++j) {
      Eigen::MatrixXd S = Eigen::MatrixXd::Zero(14, 14);
      S.topLeftCorner(7, 7) = test::RandomSpd(7, 0.05, rng);
      Eigen::MatrixXd out = test::RandomSpd(7, 0.05, rng);
      // D Σ D with D = diag(s I₃, I₄) keeps it SPD and scales the position trace by s²
      const double s = std::sqrt(v[static_cast<size_t>(j)] / out.topLeftCorner(3, 3).trace());
      out.topRows(3) *= s;
      out.leftCols(3) *= s;
      S.bottomRightCorner(7, 7) = out;
      model.sigma[j][0] = S;
    }
  }
};

/// Σ̂ = (Σ_j w_j Σ_j⁻¹)⁻¹, μ̂ = Σ̂ Σ_j w_j Σ_j⁻¹ μ_j, with explicit inverses (a 7×7 check).
void WeightedProduct(const std::vector<Eigen::VectorXd>& mu, const std::vector<Eigen::MatrixXd>& S,
                     const Eigen::VectorXd& w, Eigen::VectorXd* mean, Eigen::MatrixXd* cov) {
  Eigen::MatrixXd precision = Eigen::MatrixXd::Zero(7, 7);
  Eigen::VectorXd eta = Eigen::VectorXd::Zero(7);
  for (size_t j = 0; j < mu.size(); ++j) {
    const Eigen::MatrixXd lambda = S[j].inverse();
    precision += w(static_cast<Eigen::Index>(j)) * lambda;
    eta += w(static_cast<Eigen::Index>(j)) * lambda * mu[j];
  }
  *cov = precision.inverse();
  *mean = *cov * eta;
}

TEST(RelevanceGmrTest, OneStateIsTheHandWeightedProduct) {
  for (int P : {2, 3}) {
    // spreads 1, 3 (w = 3/4, 1/4) and 1, 2, 4 (w = 4/7, 2/7, 1/7), as in HandComputedWeights
    const std::vector<double> v =
        P == 2 ? std::vector<double>{1.0, 3.0} : std::vector<double>{1.0, 2.0, 4.0};
    const Eigen::VectorXd w_hand = P == 2 ? Eigen::VectorXd(Eigen::Vector2d(0.75, 0.25))
                                          : Eigen::VectorXd(Eigen::Vector3d(4, 2, 1) / 7.0);
    const UncorrelatedCase c(v, 200 + P);
    std::mt19937 rng(300 + P);
    AdaptedModel adapted(c.model);
    std::vector<core::Pose> frames;
    for (int j = 0; j < P; ++j) frames.push_back(test::RandomPose(rng));
    ASSERT_EQ(adapted.Adapt(frames), core::Status::kOk);
    GmrOptions options;
    options.normalize_quaternion = false;
    options.weighting = FrameWeighting::kRelevance;
    Gmr gmr(adapted, options);
    GmrResult r = gmr.MakeResult();
    const Eigen::VectorXd x = c.model.mu[0][0].head(7) + 0.1 * Eigen::VectorXd::Ones(7);
    ASSERT_EQ(gmr.Step(x, &r), core::Status::kOk);
    EXPECT_TRUE(CompareMatrices(r.frame_weight, w_hand, 1e-14)) << "P = " << P;
    std::vector<Eigen::VectorXd> mu;
    std::vector<Eigen::MatrixXd> S;
    for (int j = 0; j < P; ++j) {
      mu.push_back(adapted.frame_mean(j, 0).tail(7));
      S.push_back(adapted.frame_covariance(j, 0).bottomRightCorner(7, 7));
      // frame j's covariance is Σ_j / w_j, its mean the marginal's
      EXPECT_TRUE(CompareMatrices(r.frame_mean[j], mu.back(), kTol));
      EXPECT_TRUE(CompareMatrices(r.frame_covariance[j], S.back() / w_hand(j), kTol));
    }
    Eigen::VectorXd mean;
    Eigen::MatrixXd cov;
    WeightedProduct(mu, S, w_hand, &mean, &cov);
    EXPECT_TRUE(CompareMatrices(r.mean, mean, kTol)) << "P = " << P;
    EXPECT_TRUE(CompareMatrices(r.covariance, cov, kTol)) << "P = " << P;
    // nothing depends on the input: the Jacobian vanishes
    EXPECT_LT(r.jacobian.norm(), 1e-12);
    // the weighting matters here: the plain product is elsewhere
    Eigen::VectorXd plain_mean;
    Eigen::MatrixXd plain_cov;
    WeightedProduct(mu, S, Eigen::VectorXd::Ones(P), &plain_mean, &plain_cov);
    EXPECT_GT((plain_mean - mean).norm(), 1e-3) << "P = " << P;
  }
}

// Equal spreads: w_j = 1/P, so the mean is the plain product's and the covariance P times its.
TEST(RelevanceGmrTest, EqualSpreadsKeepThePlainProductsMean) {
  const UncorrelatedCase c({2.0, 2.0}, 210);
  std::mt19937 rng(310);
  AdaptedModel adapted(c.model);
  ASSERT_EQ(adapted.Adapt({test::RandomPose(rng), test::RandomPose(rng)}), core::Status::kOk);
  GmrOptions options;
  options.normalize_quaternion = false;
  Gmr plain(adapted, options);
  options.weighting = FrameWeighting::kRelevance;
  Gmr weighted(adapted, options);
  GmrResult a = plain.MakeResult(), b = weighted.MakeResult();
  const Eigen::VectorXd x = c.model.mu[0][0].head(7);
  ASSERT_EQ(plain.Step(x, &a), core::Status::kOk);
  ASSERT_EQ(weighted.Step(x, &b), core::Status::kOk);
  EXPECT_TRUE(CompareMatrices(b.frame_weight, Eigen::Vector2d(0.5, 0.5), kWeightTol));
  EXPECT_TRUE(CompareMatrices(a.frame_weight, Eigen::Vector2d(1.0, 1.0), 0.0));
  EXPECT_TRUE(CompareMatrices(b.mean, a.mean, kTol));
  EXPECT_TRUE(CompareMatrices(b.covariance, 2.0 * a.covariance, kTol));
}

// A mixture of states: w_j(x) = Σ_k h_k(x) w_kj under frame j's responsibilities, frame j's
// covariance divided by it, and the product the hand formula, on every path of Gmr::Step (the
// fixed-size pose layout with two and three frames, the fixed-size phase layout, the dynamic one
// for another input size or for more than four frames).
TEST(RelevanceGmrTest, MixtureWeightsAreTheResponsibilityAverageOnEveryPath) {
  struct Layout {
    int din, P;
  };
  for (const Layout layout :
       {Layout{7, 2}, Layout{7, 3}, Layout{7, 5}, Layout{3, 2}, Layout{1, 2}}) {
    const int din = layout.din, P = layout.P;
    std::mt19937 rng(400 + 10 * din + P);
    const TpHsmm m = test::RandomModel(5, P, din, rng, 0.15, 0.05);
    AdaptedModel adapted(m);
    std::vector<core::Pose> frames;
    for (int j = 0; j < P; ++j) frames.push_back(test::RandomPose(rng));
    ASSERT_EQ(adapted.Adapt(frames), core::Status::kOk);
    GmrOptions options;
    options.normalize_quaternion = false;
    Gmr plain(adapted, options);
    options.weighting = FrameWeighting::kRelevance;
    Gmr weighted(adapted, options);
    const Eigen::MatrixXd w_kj = FrameRelevance(m);
    GmrResult a = plain.MakeResult(), b = weighted.MakeResult();
    int mixed = 0;
    for (int query = 0; query < 4; ++query) {
      const Eigen::VectorXd x = 0.5 * (adapted.frame_mean(0, query).head(din) +
                                       adapted.frame_mean(0, query + 1).head(din));
      ASSERT_EQ(plain.Step(x, &a), core::Status::kOk);
      ASSERT_EQ(weighted.Step(x, &b), core::Status::kOk);
      // Eq. (7) is not changed by the weighting (kInput)
      EXPECT_TRUE(CompareMatrices(b.responsibility, a.responsibility, 0.0));
      mixed += a.responsibility.col(0).maxCoeff() < 0.999;
      std::vector<Eigen::VectorXd> mu;
      std::vector<Eigen::MatrixXd> S;
      Eigen::VectorXd w(P);
      for (int j = 0; j < P; ++j) {
        w(j) = a.responsibility.col(j).dot(w_kj.col(j));
        mu.push_back(a.frame_mean[j]);
        S.push_back(a.frame_covariance[j]);
        EXPECT_TRUE(CompareMatrices(b.frame_mean[j], a.frame_mean[j], 0.0));
        EXPECT_TRUE(CompareMatrices(b.frame_covariance[j], a.frame_covariance[j] / w(j), kTol));
      }
      EXPECT_TRUE(CompareMatrices(b.frame_weight, w, 1e-14));
      Eigen::VectorXd mean;
      Eigen::MatrixXd cov;
      WeightedProduct(mu, S, w, &mean, &cov);
      EXPECT_TRUE(CompareMatrices(b.mean, mean, kTol)) << "D_in = " << din << ", P = " << P;
      EXPECT_TRUE(CompareMatrices(b.covariance, cov, kTol)) << "D_in = " << din << ", P = " << P;
    }
    EXPECT_GT(mixed, 0) << "D_in = " << din << ", P = " << P;
  }
}

}  // namespace
}  // namespace teleassist::hsmm
