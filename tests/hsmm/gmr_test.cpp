#include "teleassist/hsmm/gmr.hpp"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "random_model.hpp"
#include "teleassist/gauss/gaussian.hpp"
#include "teleassist/hsmm/adapt.hpp"
#include "testing.hpp"

namespace teleassist::hsmm {
namespace {

constexpr double kTol = 1e-10;  // a handful of Cholesky solves on 7-D blocks of scale 0.05
// central differences with step h: truncation h²|f'''|/6 ≈ 2e-9 for |f'''| ≲ 1e2 (responsibilities
// change over ~0.1), rounding ε|f|/h ≈ 2e-11; 1e-6 leaves a wide margin over both
constexpr double kFdStep = 1e-5;
constexpr double kFdTol = 1e-6;

Eigen::MatrixXd FiniteDifferenceJacobian(Gmr& gmr, const Eigen::VectorXd& x, GmrResult* scratch) {
  const int din = static_cast<int>(x.size());
  Eigen::MatrixXd J(scratch->mean.size(), din);
  for (int l = 0; l < din; ++l) {
    Eigen::VectorXd xp = x, xm = x;
    xp(l) += kFdStep;
    xm(l) -= kFdStep;
    gmr.ResetContinuity();
    gmr.Step(xp, scratch);
    const Eigen::VectorXd fp = scratch->mean;
    gmr.ResetContinuity();
    gmr.Step(xm, scratch);
    J.col(l) = (fp - scratch->mean) / (2 * kFdStep);
  }
  return J;
}

TEST(GmrTest, OneStateEqualsConditioning) {
  std::mt19937 rng(51);
  const TpHsmm m = test::RandomModel(1, 1, 7, rng);
  AdaptedModel adapted(m);
  GmrOptions options;
  options.normalize_quaternion = false;
  options.align_input_quaternion = false;
  Gmr gmr(adapted, options);
  GmrResult r = gmr.MakeResult();
  const Eigen::VectorXd x = m.mu[0][0].head(7) + 0.05 * Eigen::VectorXd::Ones(7);
  gmr.Step(x, &r);
  ASSERT_TRUE(r.valid);
  const gauss::Gaussian c = gauss::Condition(gauss::Gaussian(m.mu[0][0], m.sigma[0][0]), 7, x);
  EXPECT_TRUE(testing::CompareMatrices(r.mean, c.mean(), kTol));
  EXPECT_TRUE(testing::CompareMatrices(r.covariance, c.covariance(), kTol));
  // the Jacobian of a single linear-Gaussian conditional is Σ_OI Σ_II⁻¹
  const Eigen::MatrixXd& S = m.sigma[0][0];
  const Eigen::MatrixXd gain =
      S.topLeftCorner(7, 7).llt().solve(S.topRightCorner(7, 7)).transpose();
  EXPECT_TRUE(testing::CompareMatrices(r.jacobian, gain, kTol));
}

// A copy (frame, state) uses the output marginal: with one state, the result is N(μ^O, Σ^OO) and
// the Jacobian is zero; a model without a recorded regularisation has no copy frames, and a
// learned affine copy (o = R x + c, regularised by λ) is detected at λ ≤ eig(Σ^{O|I}) ≤ 2λ.
TEST(GmrTest, CopyFrameUsesTheOutputMarginal) {
  std::mt19937 rng(52);
  const TpHsmm m = test::RandomModel(1, 1, 7, rng);
  AdaptedModel adapted(m);
  GmrOptions options;
  options.normalize_quaternion = false;
  options.align_input_quaternion = false;
  Gmr plain(adapted, options);
  EXPECT_FALSE(plain.is_copy(0, 0));  // training.reg_absolute = 0: no floor known
  options.copy_regularization = 1e3;  // every (frame, state) below 4 · 1e3
  Gmr gmr(adapted, options);
  ASSERT_TRUE(gmr.is_copy(0, 0));
  GmrResult r = gmr.MakeResult();
  const Eigen::VectorXd x = m.mu[0][0].head(7) + 0.05 * Eigen::VectorXd::Ones(7);
  ASSERT_EQ(gmr.Step(x, &r), core::Status::kOk);
  EXPECT_TRUE(testing::CompareMatrices(r.mean, m.mu[0][0].tail(7), kTol));
  EXPECT_TRUE(testing::CompareMatrices(r.covariance, m.sigma[0][0].bottomRightCorner(7, 7), kTol));
  EXPECT_TRUE(testing::CompareMatrices(r.jacobian, Eigen::MatrixXd::Zero(7, 7), 0.0));
  options.marginal_in_copy_frames = false;  // detected, not used
  Gmr off(adapted, options);
  EXPECT_TRUE(off.is_copy(0, 0));
  GmrResult ro = off.MakeResult(), rp = plain.MakeResult();
  ASSERT_EQ(off.Step(x, &ro), core::Status::kOk);
  ASSERT_EQ(plain.Step(x, &rp), core::Status::kOk);
  EXPECT_TRUE(testing::CompareMatrices(ro.mean, rp.mean, 0.0));

  // an exact affine copy regularised by λ: Σ = [[S + λI, S Mᵀ], [M S, M S Mᵀ + λI]]
  const double lambda = 1e-4;
  TpHsmm c = m;
  const Eigen::MatrixXd S = m.sigma[0][0].topLeftCorner(7, 7);
  const Eigen::MatrixXd M = Eigen::MatrixXd::Identity(7, 7);
  c.sigma[0][0].topLeftCorner(7, 7) = S + lambda * Eigen::MatrixXd::Identity(7, 7);
  c.sigma[0][0].topRightCorner(7, 7) = S * M.transpose();
  c.sigma[0][0].bottomLeftCorner(7, 7) = M * S;
  c.sigma[0][0].bottomRightCorner(7, 7) = M * S * M.transpose() + lambda * M * M.transpose();
  c.training.reg_absolute = lambda;
  AdaptedModel ca(c);
  Gmr detect(ca);
  EXPECT_TRUE(detect.is_copy(0, 0));
  EXPECT_GE(detect.conditional_max_eigenvalue(0, 0), lambda * (1.0 - 1e-9));
  EXPECT_LE(detect.conditional_max_eigenvalue(0, 0), 2.0 * lambda * (1.0 + 1e-9));
  GmrOptions bad;
  bad.copy_floor_factor = -1.0;
  EXPECT_THROW(Gmr(adapted, bad), std::invalid_argument);
}

TEST(GmrTest, OneStateTwoFramesIsProductOfConditionals) {
  std::mt19937 rng(52);
  const TpHsmm m = test::RandomModel(1, 2, 7, rng);
  AdaptedModel adapted(m);
  adapted.Adapt(std::vector<core::Pose>{test::RandomPose(rng), test::RandomPose(rng)});
  GmrOptions options;
  options.normalize_quaternion = false;
  Gmr gmr(adapted, options);
  GmrResult r = gmr.MakeResult();
  const Eigen::VectorXd x = adapted.frame_mean(0, 0).head(7);
  gmr.Step(x, &r);
  std::vector<gauss::Gaussian> conditionals;
  for (int j = 0; j < 2; ++j) {
    conditionals.push_back(gauss::Condition(
        gauss::Gaussian(adapted.frame_mean(j, 0), adapted.frame_covariance(j, 0)), 7, x));
  }
  const gauss::Gaussian p = gauss::Product(conditionals);
  EXPECT_TRUE(testing::CompareMatrices(r.mean, p.mean(), kTol));
  EXPECT_TRUE(testing::CompareMatrices(r.covariance, p.covariance(), kTol));
}

// Eq. (5)–(9) and the product over frames written out with the gauss module (conditioning,
// mixture moments, product of Gaussians) for 7 mixed states: the fixed-size path's skipped
// negligible states and its closed-form two-frame product (three frames: the precision sum) agree
TEST(GmrTest, MixedStatesAgreeWithTheDirectFormulas) {
  for (int P : {2, 3}) {
    std::mt19937 rng(54 + P);
    const TpHsmm m = test::RandomModel(7, P, 7, rng, 0.4, 0.002);
    AdaptedModel adapted(m);
    std::vector<core::Pose> frames;
    for (int j = 0; j < P; ++j) frames.push_back(test::RandomPose(rng));
    adapted.Adapt(frames);
    GmrOptions options;
    options.normalize_quaternion = false;
    options.marginal_in_copy_frames = false;
    Gmr gmr(adapted, options);
    GmrResult r = gmr.MakeResult();
    int mixed = 0, skipped = 0;
    for (int query = 0; query < 4; ++query) {
      // between two states' inputs: several responsibilities matter, others are negligible
      const Eigen::VectorXd x =
          0.5 * (adapted.frame_mean(0, query).head(7) + adapted.frame_mean(0, query + 1).head(7));
      ASSERT_EQ(gmr.Step(x, &r), core::Status::kOk);
      std::vector<gauss::Gaussian> per_frame;
      for (int j = 0; j < P; ++j) {
        Eigen::VectorXd h(7);
        std::vector<gauss::Gaussian> cond;
        for (int k = 0; k < 7; ++k) {
          const gauss::Gaussian joint(adapted.frame_mean(j, k), adapted.frame_covariance(j, k));
          h(k) = std::log(m.mixing(k)) + gauss::Marginal(joint, 0, 7).LogDensity(x);
          cond.push_back(gauss::Condition(joint, 7, x));
        }
        h = (h.array() - h.maxCoeff()).exp();
        h /= h.sum();
        EXPECT_TRUE(testing::CompareMatrices(r.responsibility.col(j), h, 1e-12));
        Eigen::VectorXd mean = Eigen::VectorXd::Zero(7);
        Eigen::MatrixXd second = Eigen::MatrixXd::Zero(7, 7);
        for (int k = 0; k < 7; ++k) {
          mean += h(k) * cond[k].mean();
          second += h(k) * (cond[k].covariance() + cond[k].mean() * cond[k].mean().transpose());
        }
        per_frame.emplace_back(mean, second - mean * mean.transpose());
        EXPECT_TRUE(testing::CompareMatrices(r.frame_mean[j], mean, kTol));
        EXPECT_TRUE(
            testing::CompareMatrices(r.frame_covariance[j], per_frame.back().covariance(), kTol));
      }
      const gauss::Gaussian product = gauss::Product(per_frame);
      EXPECT_TRUE(testing::CompareMatrices(r.mean, product.mean(), kTol)) << "P = " << P;
      EXPECT_TRUE(testing::CompareMatrices(r.covariance, product.covariance(), kTol))
          << "P = " << P;
      mixed += r.responsibility.maxCoeff() < 0.999;
      skipped += (r.responsibility.array() == 0.0).count();
    }
    // the queries exercised both the mixture and the skipping of negligible states
    EXPECT_GT(mixed, 0) << "P = " << P;
    EXPECT_GT(skipped, 0) << "P = " << P;
  }
}

TEST(GmrTest, ResponsibilitiesAreEquationSeven) {
  std::mt19937 rng(53);
  TpHsmm m = test::RandomModel(3, 1, 7, rng);
  m.mixing = Eigen::Vector3d(0.5, 0.3, 0.2);
  AdaptedModel adapted(m);
  Gmr gmr(adapted);
  GmrResult r = gmr.MakeResult();
  const Eigen::VectorXd x = m.mu[0][1].head(7);
  gmr.Step(x, &r);
  Eigen::Vector3d h;
  for (int k = 0; k < 3; ++k) {
    h(k) =
        m.mixing(k) *
        std::exp(gauss::Marginal(gauss::Gaussian(m.mu[0][k], m.sigma[0][k]), 0, 7).LogDensity(x));
  }
  h /= h.sum();
  EXPECT_TRUE(testing::CompareMatrices(r.responsibility.col(0), h, 1e-12));
  EXPECT_NEAR(r.mean.segment<4>(3).norm(), 1.0, 1e-15);
}

class GmrJacobianTest : public ::testing::TestWithParam<int> {};  // number of frames

TEST_P(GmrJacobianTest, PoseInputMatchesFiniteDifferences) {
  const int P = GetParam();
  std::mt19937 rng(60 + P);
  const TpHsmm m = test::RandomModel(7, P, 7, rng, 0.15, 0.05);
  AdaptedModel adapted(m);
  std::vector<core::Pose> frames;
  for (int j = 0; j < P; ++j) frames.push_back(test::RandomPose(rng));
  adapted.Adapt(frames);
  for (bool normalize : {false, true}) {
    GmrOptions options;
    options.normalize_quaternion = normalize;
    Gmr gmr(adapted, options);
    GmrResult r = gmr.MakeResult(), scratch = gmr.MakeResult();
    for (int trial = 0; trial < 6; ++trial) {
      Eigen::VectorXd x = adapted.frame_mean(0, trial / 2).head(7);
      x.head(3) += 0.05 * Eigen::Vector3d::Ones();
      // odd trials: the same rotation as −q, which GMR flips into the model's hemisphere; the
      // Jacobian is that of the function of the input as given (its quaternion columns flip)
      if (trial % 2 == 1) x.tail<4>() *= -1.0;
      gmr.ResetContinuity();
      ASSERT_EQ(gmr.Step(x, &r), core::Status::kOk);
      ASSERT_TRUE(r.valid);
      if (trial % 2 == 1) {
        GmrResult unflipped = gmr.MakeResult();
        Eigen::VectorXd x_pos = x;
        x_pos.tail<4>() *= -1.0;
        gmr.ResetContinuity();
        ASSERT_EQ(gmr.Step(x_pos, &unflipped), core::Status::kOk);
        EXPECT_TRUE(testing::CompareMatrices(r.mean, unflipped.mean, 0.0));
        EXPECT_TRUE(
            testing::CompareMatrices(r.jacobian.leftCols(3), unflipped.jacobian.leftCols(3), 0.0));
        EXPECT_TRUE(testing::CompareMatrices(r.jacobian.rightCols(4),
                                             -unflipped.jacobian.rightCols(4), 0.0));
      }
      // the mixture must be mixed, or the test would not exercise the h_k terms
      EXPECT_LT(r.responsibility.col(0).maxCoeff(), 0.999);
      const Eigen::MatrixXd fd = FiniteDifferenceJacobian(gmr, x, &scratch);
      EXPECT_TRUE(testing::CompareMatrices(r.jacobian, fd, kFdTol * std::max(1.0, fd.norm())))
          << "P = " << P << ", normalize = " << normalize;
      // per-frame Jacobian of ALGORITHMS.md against differences of the frame mean
      for (int j = 0; j < P; ++j) {
        Eigen::MatrixXd fdj(7, 7);
        for (int l = 0; l < 7; ++l) {
          Eigen::VectorXd xp = x, xm = x;
          xp(l) += kFdStep;
          xm(l) -= kFdStep;
          gmr.Step(xp, &scratch);
          const Eigen::VectorXd fp = scratch.frame_mean[j];
          gmr.Step(xm, &scratch);
          fdj.col(l) = (fp - scratch.frame_mean[j]) / (2 * kFdStep);
        }
        EXPECT_TRUE(
            testing::CompareMatrices(r.frame_jacobian[j], fdj, kFdTol * std::max(1.0, fdj.norm())));
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Frames, GmrJacobianTest, ::testing::Values(1, 2));

TEST(GmrTest, PhaseJacobianMatchesFiniteDifferences) {
  std::mt19937 rng(70);
  TpHsmm m = test::RandomModel(5, 2, 1, rng, 0.3, 0.05);
  for (int j = 0; j < 2; ++j) {
    for (int i = 0; i < 5; ++i) {
      m.mu[j][i](0) = (i + 0.5) / 5.0;  // states spread along the phase
      m.sigma[j][i].row(0) *= 0.2;
      m.sigma[j][i].col(0) *= 0.2;
    }
  }
  AdaptedModel adapted(m);
  adapted.Adapt(std::vector<core::Pose>{test::RandomPose(rng), test::RandomPose(rng)});
  Gmr gmr(adapted);
  GmrResult r = gmr.MakeResult(), scratch = gmr.MakeResult();
  for (double s : {0.05, 0.33, 0.5, 0.81}) {
    gmr.ResetContinuity();
    gmr.StepPhase(s, &r);
    ASSERT_TRUE(r.valid);
    ASSERT_EQ(r.jacobian.cols(), 1);
    gmr.ResetContinuity();
    gmr.StepPhase(s + kFdStep, &scratch);
    const Eigen::VectorXd fp = scratch.mean;
    gmr.ResetContinuity();
    gmr.StepPhase(s - kFdStep, &scratch);
    const Eigen::VectorXd fd = (fp - scratch.mean) / (2 * kFdStep);
    EXPECT_TRUE(testing::CompareMatrices(r.jacobian, fd, kFdTol * std::max(1.0, fd.norm())))
        << "s = " << s;
  }
}

TEST(GmrTest, QuaternionContinuityAndInputHemisphere) {
  std::mt19937 rng(71);
  const TpHsmm m = test::RandomModel(3, 1, 7, rng);
  AdaptedModel adapted(m);
  Gmr gmr(adapted);
  GmrResult a = gmr.MakeResult(), b = gmr.MakeResult();
  Eigen::VectorXd x = m.mu[0][0].head(7);
  gmr.Step(x, &a);
  x.tail<4>() = -x.tail<4>();  // the same rotation
  gmr.Step(x, &b);
  EXPECT_TRUE(testing::CompareMatrices(a.mean, b.mean, 1e-12));
  // a NaN input leaves the result flagged invalid
  x(0) = std::nan("");
  EXPECT_EQ(gmr.Step(x, &b), core::Status::kNotFinite);
  EXPECT_FALSE(b.valid);
  EXPECT_EQ(gmr.Step(Eigen::VectorXd::Zero(3), &b), core::Status::kSizeMismatch);
}

TEST(GmrTest, ReadaptationIsNeverServedFromAStaleCache) {
  std::mt19937 rng(72);
  const TpHsmm m = test::RandomModel(3, 2, 7, rng);
  AdaptedModel adapted(m);
  ASSERT_EQ(adapted.Adapt({test::RandomPose(rng), test::RandomPose(rng)}), core::Status::kOk);
  Gmr gmr(adapted);
  GmrResult r = gmr.MakeResult();
  const Eigen::VectorXd x = m.mu[0][1].head(7);
  ASSERT_EQ(gmr.Step(x, &r), core::Status::kOk);
  // the frames move: the next query uses the new adaptation, as a fresh workspace would
  ASSERT_EQ(adapted.Adapt({test::RandomPose(rng), test::RandomPose(rng)}), core::Status::kOk);
  Gmr fresh(adapted);
  GmrResult expected = fresh.MakeResult();
  gmr.ResetContinuity();
  ASSERT_EQ(gmr.Step(x, &r), core::Status::kOk);
  ASSERT_EQ(fresh.Step(x, &expected), core::Status::kOk);
  EXPECT_TRUE(testing::CompareMatrices(r.mean, expected.mean, 0.0));
  // a failed adaptation is reported, not answered from the old cache
  EXPECT_EQ(adapted.Adapt(std::vector<core::Pose>{core::Pose()}), core::Status::kSizeMismatch);
  EXPECT_EQ(gmr.Step(x, &r), core::Status::kNotReset);
  EXPECT_FALSE(r.valid);
}

}  // namespace
}  // namespace teleassist::hsmm
