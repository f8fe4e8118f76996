// GMR's responsibilities (gmr.hpp): under the adapted output (GmrOptions::responsibility
// kAdaptedOutput) against Eq. (7) written out with the gauss module; given from outside
// (Gmr::Step(x, h, result)) against the states' conditionals and against Step(x); and the
// Jacobian of every combination of weighting, responsibility and given responsibilities against
// central finite differences of the mean.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "random_model.hpp"
#include "teleassist/gauss/gaussian.hpp"
#include "teleassist/hsmm/adapt.hpp"
#include "teleassist/hsmm/gmr.hpp"
#include "teleassist/hsmm/relevance.hpp"
#include "testing.hpp"

namespace teleassist::hsmm {
namespace {

using teleassist::testing::CompareMatrices;
using Responsibility = GmrOptions::Responsibility;

constexpr double kTol = 1e-10;  // Cholesky solves on 7-D blocks of scale 0.05 (gmr_test.cpp)
// central differences as gmr_test.cpp: step 1e-5, truncation h²|f'''|/6 ≈ 2e-9 for |f'''| ≲ 1e2
// (responsibilities change over ~0.1), rounding ε|f|/h ≈ 2e-11; 1e-6 relative leaves a margin
constexpr double kFdStep = 1e-5;
constexpr double kFdTol = 1e-6;

/// Step() with the responsibilities `h` when given, Eq. (7)'s otherwise.
core::Status StepWith(Gmr& gmr, const Eigen::VectorXd& x, const Eigen::VectorXd* h, GmrResult* r) {
  return h != nullptr ? gmr.Step(x, *h, r) : gmr.Step(x, r);
}

/// Central differences of the mean (frame < 0) or of frame `frame`'s mean, h held as given.
Eigen::MatrixXd FiniteDifferences(Gmr& gmr, const Eigen::VectorXd& x, const Eigen::VectorXd* h,
                                  int frame, GmrResult* scratch) {
  Eigen::MatrixXd J(7, x.size());
  for (Eigen::Index l = 0; l < x.size(); ++l) {
    Eigen::VectorXd xp = x, xm = x;
    xp(l) += kFdStep;
    xm(l) -= kFdStep;
    gmr.ResetContinuity();
    EXPECT_EQ(StepWith(gmr, xp, h, scratch), core::Status::kOk);
    const Eigen::VectorXd fp = frame < 0 ? scratch->mean : scratch->frame_mean[frame];
    gmr.ResetContinuity();
    EXPECT_EQ(StepWith(gmr, xm, h, scratch), core::Status::kOk);
    const Eigen::VectorXd fm = frame < 0 ? scratch->mean : scratch->frame_mean[frame];
    J.col(l) = (fp - fm) / (2 * kFdStep);
  }
  return J;
}

/// N(μ̄_k, Σ̄_k): the product over frames of state k's adapted output marginals, frame j's
/// covariance divided by w(k, j) (all ones: the plain product).
gauss::Gaussian AdaptedOutputProduct(const AdaptedModel& adapted, int k, const Eigen::MatrixXd& w) {
  std::vector<Eigen::VectorXd> means;
  std::vector<Eigen::MatrixXd> covariances;
  for (int j = 0; j < adapted.num_frames(); ++j) {
    means.push_back(adapted.frame_mean(j, k).tail(7));
    covariances.push_back(adapted.frame_covariance(j, k).bottomRightCorner(7, 7) / w(k, j));
  }
  return gauss::Product(means, covariances);
}

/// A point on the segment a–b where states sa and sb have equal responsibility in frame 0
/// (bisection).
Eigen::VectorXd BalancedQuery(Gmr& gmr, const Eigen::VectorXd& a, const Eigen::VectorXd& b, int sa,
                              int sb) {
  GmrResult r = gmr.MakeResult();
  double lo = 0.0, hi = 1.0;
  for (int iteration = 0; iteration < 50; ++iteration) {
    const double t = 0.5 * (lo + hi);
    gmr.ResetContinuity();
    gmr.Step((1.0 - t) * a + t * b, &r);
    (r.responsibility(sa, 0) > r.responsibility(sb, 0) ? lo : hi) = t;
  }
  gmr.ResetContinuity();
  return (1.0 - lo) * a + lo * b;
}

/// Queries that mix states: for pairs of states (k, l), the balanced point between their centres
/// (`centre[k]`) when no state has more than 0.9 of the responsibility there; at most `count`.
std::vector<Eigen::VectorXd> MixedQueries(Gmr& gmr, const std::vector<Eigen::VectorXd>& centre,
                                          size_t count) {
  std::vector<Eigen::VectorXd> out;
  GmrResult r = gmr.MakeResult();
  const int K = static_cast<int>(centre.size());
  for (int k = 0; k < K && out.size() < count; ++k) {
    for (int l = k + 1; l < K && out.size() < count; ++l) {
      const Eigen::VectorXd x = BalancedQuery(gmr, centre[k], centre[l], k, l);
      gmr.Step(x, &r);
      if (r.responsibility.col(0).maxCoeff() < 0.9) out.push_back(x);
    }
  }
  gmr.ResetContinuity();
  return out;
}

/// The states' centres under the responsibilities of `options`: the input means (kInput) or the
/// adapted output products (kAdaptedOutput, with the weights w).
std::vector<Eigen::VectorXd> Centres(const AdaptedModel& adapted, Responsibility responsibility,
                                     const Eigen::MatrixXd& w) {
  std::vector<Eigen::VectorXd> out;
  for (int k = 0; k < adapted.num_states(); ++k) {
    out.push_back(responsibility == Responsibility::kInput
                      ? Eigen::VectorXd(adapted.frame_mean(0, k).head(7))
                      : AdaptedOutputProduct(adapted, k, w).mean());
  }
  return out;
}

std::vector<core::Pose> RandomFrames(int P, std::mt19937& rng) {
  std::vector<core::Pose> frames;
  for (int j = 0; j < P; ++j) frames.push_back(test::RandomPose(rng));
  return frames;
}

// ------------------------------------------------------------------------------------------------
// responsibilities under the adapted output

// h_k ∝ π_k N(x | μ̄_k, Σ̄_k), the same in every frame; N(μ̄_k, Σ̄_k) the (weighted) product of the
// state's adapted output marginals
TEST(GmrResponsibilityTest, AdaptedOutputIsEquationSevenUnderTheOutputProduct) {
  for (FrameWeighting weighting : {FrameWeighting::kProduct, FrameWeighting::kRelevance}) {
    std::mt19937 rng(500);
    TpHsmm m = test::RandomModel(4, 2, 7, rng, 0.15, 0.05);
    m.mixing = Eigen::Vector4d(0.1, 0.2, 0.3, 0.4);
    AdaptedModel adapted(m);
    ASSERT_EQ(adapted.Adapt(RandomFrames(2, rng)), core::Status::kOk);
    GmrOptions options;
    options.weighting = weighting;
    options.responsibility = Responsibility::kAdaptedOutput;
    options.align_input_quaternion = false;  // x is compared with μ̄_k as given
    Gmr gmr(adapted, options);
    const Eigen::MatrixXd w = weighting == FrameWeighting::kRelevance
                                  ? FrameRelevance(m)
                                  : Eigen::MatrixXd::Ones(4, 2).eval();
    std::vector<gauss::Gaussian> bar;
    for (int k = 0; k < 4; ++k) bar.push_back(AdaptedOutputProduct(adapted, k, w));
    const std::vector<Eigen::VectorXd> queries =
        MixedQueries(gmr, Centres(adapted, Responsibility::kAdaptedOutput, w), 1);
    ASSERT_EQ(queries.size(), 1u);
    const Eigen::VectorXd& x = queries.front();
    GmrResult r = gmr.MakeResult();
    ASSERT_EQ(gmr.Step(x, &r), core::Status::kOk);
    Eigen::Vector4d h;
    for (int k = 0; k < 4; ++k) h(k) = std::log(m.mixing(k)) + bar[k].LogDensity(x);
    h = (h.array() - h.maxCoeff()).exp();
    h /= h.sum();
    for (int j = 0; j < 2; ++j) EXPECT_TRUE(CompareMatrices(r.responsibility.col(j), h, 1e-12));
    EXPECT_LT(h.maxCoeff(), 0.9);  // the query mixes states
  }
  // a phase input cannot be compared with the output
  std::mt19937 rng(501);
  const TpHsmm phase = test::RandomModel(3, 2, 1, rng);
  AdaptedModel adapted(phase);
  GmrOptions options;
  options.responsibility = Responsibility::kAdaptedOutput;
  try {
    Gmr gmr(adapted, options);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "Gmr(): responsibilities under the adapted output need an input of the output's "
                 "size (a pose input)");
  }
}

// ------------------------------------------------------------------------------------------------
// given responsibilities

// h = e_k: every frame predicts state k's conditional N(m_kj, Σ_kj^{O|I}) (Eq. 8–9), the product
// over frames weighted by w_kj; the Jacobian is Σ̂ Σ_j w_kj (Σ_kj^{O|I})⁻¹ A_kj, A_kj = Σ^OI Σ^II⁻¹
TEST(GmrResponsibilityTest, OneHotGivesThatStatesConditional) {
  for (int P : {2, 3, 5}) {
    for (FrameWeighting weighting : {FrameWeighting::kProduct, FrameWeighting::kRelevance}) {
      std::mt19937 rng(510 + P);
      const TpHsmm m = test::RandomModel(4, P, 7, rng, 0.15, 0.05);
      AdaptedModel adapted(m);
      ASSERT_EQ(adapted.Adapt(RandomFrames(P, rng)), core::Status::kOk);
      GmrOptions options;
      options.normalize_quaternion = false;
      options.weighting = weighting;
      Gmr gmr(adapted, options);
      const Eigen::MatrixXd w = weighting == FrameWeighting::kRelevance
                                    ? FrameRelevance(m)
                                    : Eigen::MatrixXd::Ones(4, P).eval();
      GmrResult r = gmr.MakeResult();
      for (int k = 0; k < 4; ++k) {
        // away from state k's input: the other states would count under Eq. (7)
        const Eigen::VectorXd x =
            0.5 * (adapted.frame_mean(0, k).head(7) + adapted.frame_mean(0, (k + 1) % 4).head(7));
        const Eigen::VectorXd e = Eigen::VectorXd::Unit(4, k);
        ASSERT_EQ(gmr.Step(x, e, &r), core::Status::kOk);
        Eigen::MatrixXd precision = Eigen::MatrixXd::Zero(7, 7), dmu = Eigen::MatrixXd::Zero(7, 7);
        Eigen::VectorXd eta = Eigen::VectorXd::Zero(7);
        for (int j = 0; j < P; ++j) {
          const gauss::Gaussian joint(adapted.frame_mean(j, k), adapted.frame_covariance(j, k));
          const gauss::Gaussian c = gauss::Condition(joint, 7, x);
          const Eigen::MatrixXd& S = adapted.frame_covariance(j, k);
          const Eigen::MatrixXd A =
              S.topLeftCorner(7, 7).llt().solve(S.topRightCorner(7, 7)).transpose();
          EXPECT_TRUE(CompareMatrices(r.responsibility.col(j), e, 0.0));
          EXPECT_TRUE(CompareMatrices(r.frame_mean[j], c.mean(), kTol));
          EXPECT_TRUE(CompareMatrices(r.frame_covariance[j], c.covariance() / w(k, j), kTol));
          const Eigen::MatrixXd lambda = w(k, j) * c.Precision();
          precision += lambda;
          eta += lambda * c.mean();
          dmu += lambda * A;
        }
        if (weighting == FrameWeighting::kRelevance) {
          EXPECT_TRUE(CompareMatrices(r.frame_weight, w.row(k).transpose(), 1e-15));
        }
        const Eigen::MatrixXd cov = precision.inverse();
        EXPECT_TRUE(CompareMatrices(r.mean, cov * eta, kTol)) << "P = " << P << ", k = " << k;
        EXPECT_TRUE(CompareMatrices(r.covariance, cov, kTol)) << "P = " << P << ", k = " << k;
        EXPECT_TRUE(CompareMatrices(r.jacobian, cov * dmu, kTol)) << "P = " << P << ", k = " << k;
      }
    }
  }
}

/// A model whose input marginals are the same in every frame (as a learned one's: the input part
/// is the global pose, whatever the frame), so that Eq. (7) gives one column for all frames.
TpHsmm SharedInputModel(int K, int P, std::mt19937& rng) {
  TpHsmm m = test::RandomModel(K, P, 7, rng, 0.15, 0.05);
  for (int j = 1; j < P; ++j) {
    for (int k = 0; k < K; ++k) {
      // frame 0's covariance plus an SPD output term: PD, with frame 0's input block
      Eigen::MatrixXd S = m.sigma[0][k];
      S.bottomRightCorner(7, 7) += test::RandomSpd(7, 0.05, rng);
      m.sigma[j][k] = S;
    }
  }
  return m;
}

// h = Eq. (7)'s own responsibilities: the same prediction as Step(x) (only the Jacobian differs:
// the given ones are held constant); scaling h does not matter; bad h is refused
TEST(GmrResponsibilityTest, OwnResponsibilitiesGiveStep) {
  for (Responsibility responsibility : {Responsibility::kInput, Responsibility::kAdaptedOutput}) {
    for (FrameWeighting weighting : {FrameWeighting::kProduct, FrameWeighting::kRelevance}) {
      for (int P : {2, 3, 5}) {
        std::mt19937 rng(520 + P);
        const TpHsmm m = SharedInputModel(5, P, rng);
        AdaptedModel adapted(m);
        ASSERT_EQ(adapted.Adapt(RandomFrames(P, rng)), core::Status::kOk);
        GmrOptions options;
        options.weighting = weighting;
        options.responsibility = responsibility;
        // the random model's outputs need not share the inputs' quaternion hemisphere (a learned
        // model's do): compare x with μ̄_k as given
        options.align_input_quaternion = responsibility == Responsibility::kInput;
        Gmr gmr(adapted, options);
        const std::vector<Eigen::VectorXd> queries =
            MixedQueries(gmr, Centres(adapted, responsibility, Eigen::MatrixXd::Ones(5, P)), 1);
        ASSERT_EQ(queries.size(), 1u);
        const Eigen::VectorXd& x = queries.front();
        GmrResult own = gmr.MakeResult(), given = gmr.MakeResult();
        gmr.ResetContinuity();
        ASSERT_EQ(gmr.Step(x, &own), core::Status::kOk);
        const Eigen::VectorXd h = own.responsibility.col(0);
        ASSERT_LT(h.maxCoeff(), 0.9);  // mixed
        for (int j = 1; j < P; ++j) {
          ASSERT_TRUE(CompareMatrices(own.responsibility.col(j), h, 1e-12)) << "frame " << j;
        }
        for (double scale : {1.0, 3.0}) {
          gmr.ResetContinuity();
          ASSERT_EQ(gmr.Step(x, scale * h, &given), core::Status::kOk);
          EXPECT_TRUE(given.valid);
          EXPECT_TRUE(CompareMatrices(given.mean, own.mean, 1e-12)) << "P = " << P;
          EXPECT_TRUE(CompareMatrices(given.covariance, own.covariance, 1e-12));
          EXPECT_TRUE(CompareMatrices(given.responsibility, own.responsibility, 1e-12));
          EXPECT_TRUE(CompareMatrices(given.frame_weight, own.frame_weight, 1e-12));
          for (int j = 0; j < P; ++j) {
            EXPECT_TRUE(CompareMatrices(given.frame_mean[j], own.frame_mean[j], 1e-12));
            EXPECT_TRUE(CompareMatrices(given.frame_covariance[j], own.frame_covariance[j], 1e-12));
          }
        }
        // the Jacobian of Eq. (7)'s responsibilities has their derivative, the given ones' not
        EXPECT_GT((given.jacobian - own.jacobian).norm(), 1e-3);
        // refused: the result is flagged invalid
        EXPECT_EQ(gmr.Step(x, Eigen::VectorXd(h.head(4)), &given), core::Status::kSizeMismatch);
        EXPECT_FALSE(given.valid);
        Eigen::VectorXd bad = h;
        bad(0) = -0.1;
        EXPECT_EQ(gmr.Step(x, bad, &given), core::Status::kNotFinite);
        bad(0) = std::nan("");
        EXPECT_EQ(gmr.Step(x, bad, &given), core::Status::kNotFinite);
        EXPECT_EQ(gmr.Step(x, Eigen::VectorXd::Zero(5), &given), core::Status::kNotFinite);
        EXPECT_FALSE(given.valid);
      }
    }
  }
}

// ------------------------------------------------------------------------------------------------
// the Jacobian against finite differences

struct JacobianCase {
  int P;
  FrameWeighting weighting;
  Responsibility responsibility;
};

class GmrOptionsJacobianTest : public ::testing::TestWithParam<JacobianCase> {};

// compute_jacobian on every path (two frames: the closed-form product; three: precisions; five:
// the dynamic path), for Eq. (7)'s responsibilities at points mixing two states and for given
// ones (dense, and with zeros that the fixed-size path skips), held constant in the differences
TEST_P(GmrOptionsJacobianTest, MatchesFiniteDifferences) {
  const JacobianCase c = GetParam();
  std::mt19937 rng(530 + c.P);
  const TpHsmm m = test::RandomModel(5, c.P, 7, rng, 0.15, 0.05);
  AdaptedModel adapted(m);
  ASSERT_EQ(adapted.Adapt(RandomFrames(c.P, rng)), core::Status::kOk);
  const Eigen::MatrixXd w = c.weighting == FrameWeighting::kRelevance
                                ? FrameRelevance(m)
                                : Eigen::MatrixXd::Ones(5, c.P).eval();
  for (bool normalize : {false, true}) {
    GmrOptions options;
    options.normalize_quaternion = normalize;
    options.weighting = c.weighting;
    options.responsibility = c.responsibility;
    options.align_input_quaternion = c.responsibility == Responsibility::kInput;  // as above
    Gmr gmr(adapted, options);
    GmrResult r = gmr.MakeResult(), scratch = gmr.MakeResult();
    const std::vector<Eigen::VectorXd> queries =
        MixedQueries(gmr, Centres(adapted, c.responsibility, w), 2);
    ASSERT_EQ(queries.size(), 2u);
    Eigen::VectorXd dense(5), sparse(5);
    dense << 0.1, 0.3, 0.25, 0.15, 0.2;
    sparse << 0.0, 0.6, 0.0, 0.4, 0.0;
    const std::vector<const Eigen::VectorXd*> given = {nullptr, nullptr, &dense, &sparse};
    for (size_t q = 0; q < given.size(); ++q) {
      const Eigen::VectorXd& x = queries[q % 2];
      gmr.ResetContinuity();
      ASSERT_EQ(StepWith(gmr, x, given[q], &r), core::Status::kOk);
      if (given[q] == nullptr) {
        EXPECT_LT(r.responsibility.col(0).maxCoeff(), 0.9) << "the query does not mix";
      }
      const Eigen::MatrixXd fd = FiniteDifferences(gmr, x, given[q], -1, &scratch);
      EXPECT_TRUE(CompareMatrices(r.jacobian, fd, kFdTol * std::max(1.0, fd.norm())))
          << "P = " << c.P << ", normalize = " << normalize << ", query " << q;
      for (int j = 0; j < c.P; ++j) {
        const Eigen::MatrixXd fdj = FiniteDifferences(gmr, x, given[q], j, &scratch);
        EXPECT_TRUE(CompareMatrices(r.frame_jacobian[j], fdj, kFdTol * std::max(1.0, fdj.norm())))
            << "P = " << c.P << ", frame " << j << ", query " << q;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    Options, GmrOptionsJacobianTest,
    ::testing::Values(JacobianCase{2, FrameWeighting::kRelevance, Responsibility::kInput},
                      JacobianCase{3, FrameWeighting::kRelevance, Responsibility::kInput},
                      JacobianCase{5, FrameWeighting::kRelevance, Responsibility::kInput},
                      JacobianCase{2, FrameWeighting::kProduct, Responsibility::kAdaptedOutput},
                      JacobianCase{3, FrameWeighting::kProduct, Responsibility::kAdaptedOutput},
                      JacobianCase{5, FrameWeighting::kProduct, Responsibility::kAdaptedOutput},
                      JacobianCase{2, FrameWeighting::kRelevance, Responsibility::kAdaptedOutput},
                      JacobianCase{3, FrameWeighting::kRelevance, Responsibility::kAdaptedOutput},
                      JacobianCase{5, FrameWeighting::kRelevance, Responsibility::kAdaptedOutput}),
    [](const ::testing::TestParamInfo<JacobianCase>& param) {
      std::string name = std::to_string(param.param.P);
      name +=
          param.param.weighting == FrameWeighting::kRelevance ? "FramesRelevance" : "FramesProduct";
      name += param.param.responsibility == Responsibility::kInput ? "Input" : "AdaptedOutput";
      return name;
    });

}  // namespace
}  // namespace teleassist::hsmm
