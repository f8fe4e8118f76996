#include "teleassist/hsmm/adapt.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "random_model.hpp"
#include "teleassist/gauss/gaussian.hpp"
#include "teleassist/hsmm/forward.hpp"
#include "teleassist/hsmm/plan.hpp"
#include "testing.hpp"

namespace teleassist::hsmm {
namespace {

constexpr double kTol = 1e-10;  // D = 14 products and Cholesky solves of covariances ~0.05

TEST(AdaptTest, IdentityFramesReturnTheModelsGaussians) {
  std::mt19937 rng(41);
  const TpHsmm m = test::RandomModel(4, 1, 7, rng);
  AdaptedModel adapted(m);
  adapted.Adapt(std::vector<core::Pose>{core::Pose()});
  for (int i = 0; i < 4; ++i) {
    EXPECT_TRUE(testing::CompareMatrices(adapted.mean(i), m.mu[0][i], kTol));
    EXPECT_TRUE(testing::CompareMatrices(adapted.covariance(i), m.sigma[0][i], kTol));
    EXPECT_TRUE(testing::CompareMatrices(adapted.frame_mean(0, i), m.mu[0][i], 0.0));
  }
}

TEST(AdaptTest, TwoFramesGiveTheProductOfTheirImages) {
  std::mt19937 rng(42);
  const TpHsmm m = test::RandomModel(3, 2, 7, rng);
  AdaptedModel adapted(m);
  const std::vector<core::Pose> frames = {test::RandomPose(rng), test::RandomPose(rng)};
  adapted.Adapt(frames);
  for (int i = 0; i < 3; ++i) {
    std::vector<gauss::Gaussian> images;
    for (int j = 0; j < 2; ++j) {
      // the sign rule: each image in the hemisphere of the state's input quaternion
      core::Pose X = frames[j];
      const TaskFrame f0 = MakeTaskFrame(X, 7);
      const Eigen::VectorXd image_mean = f0.A * m.mu[j][i] + f0.b;
      if (image_mean.segment<4>(10).dot(m.mu[0][i].segment<4>(3)) < 0.0) X.q = -X.q;
      const TaskFrame f = MakeTaskFrame(X, 7);
      images.push_back(
          gauss::LinearTransform(gauss::Gaussian(m.mu[j][i], m.sigma[j][i]), f.A, f.b));
      EXPECT_TRUE(testing::CompareMatrices(adapted.frame_mean(j, i), images.back().mean(), kTol));
      EXPECT_TRUE(testing::CompareMatrices(adapted.frame_covariance(j, i),
                                           images.back().covariance(), kTol));
    }
    const gauss::Gaussian product = gauss::Product(images);
    EXPECT_TRUE(testing::CompareMatrices(adapted.mean(i), product.mean(), kTol));
    EXPECT_TRUE(testing::CompareMatrices(adapted.covariance(i), product.covariance(), kTol));
    // emissions through the cached factor equal the Gaussian's log-density
    const Eigen::VectorXd xi = product.mean() + 0.1 * Eigen::VectorXd::Ones(14);
    Eigen::VectorXd log_b(3), log_in(3);
    adapted.LogEmission(xi, log_b);
    EXPECT_NEAR(log_b(i), product.LogDensity(xi), 1e-8);  // |log b| ~ 1e2
    adapted.LogEmissionInput(xi.head(7), log_in);
    EXPECT_NEAR(log_in(i), gauss::Marginal(product, 0, 7).LogDensity(xi.head(7)), 1e-8);
  }
}

TEST(AdaptTest, RotatedFrameRotatesTheMeans) {
  std::mt19937 rng(43);
  const TpHsmm m = test::RandomModel(2, 1, 7, rng);
  AdaptedModel adapted(m);
  core::Pose X;
  X.p = Eigen::Vector3d(0.3, -0.2, 1.0);
  X.q = core::Quat4(std::cos(0.4), 0.0, 0.0, std::sin(0.4));  // 0.8 rad about z
  adapted.Adapt(std::vector<core::Pose>{X});
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.8, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  for (int i = 0; i < 2; ++i) {
    const Eigen::VectorXd& mu = m.mu[0][i];
    EXPECT_TRUE(testing::CompareMatrices(adapted.mean(i).head(7), mu.head(7), kTol));
    EXPECT_TRUE(
        testing::CompareMatrices(adapted.mean(i).segment<3>(7), R * mu.segment<3>(7) + X.p, kTol));
    EXPECT_TRUE(testing::CompareMatrices(adapted.mean(i).tail<4>(),
                                         core::QuatMultiply(X.q, mu.tail<4>()), kTol));
    EXPECT_TRUE(testing::CompareMatrices(adapted.covariance(i).block<3, 3>(7, 7),
                                         R * m.sigma[0][i].block<3, 3>(7, 7) * R.transpose(),
                                         kTol));
  }
}

TEST(AdaptTest, Errors) {
  std::mt19937 rng(44);
  TpHsmm m = test::RandomModel(2, 2, 7, rng);
  AdaptedModel adapted(m);
  // per re-plan setter: statuses, no throw
  EXPECT_EQ(adapted.Adapt(std::vector<core::Pose>{core::Pose()}), core::Status::kSizeMismatch);
  EXPECT_FALSE(adapted.valid());
  core::Pose nan_pose;
  nan_pose.p(1) = std::nan("");
  EXPECT_EQ(adapted.Adapt(std::vector<core::Pose>{nan_pose, core::Pose()}),
            core::Status::kNotFinite);
  core::Pose zero_q;
  zero_q.q.setZero();
  EXPECT_EQ(adapted.Adapt(std::vector<core::Pose>{core::Pose(), zero_q}), core::Status::kNotFinite);
  Eigen::VectorXd out(2);
  adapted.LogEmission(adapted.mean(0), out);  // invalid adaptation: no state explains anything
  EXPECT_TRUE((out.array() == -std::numeric_limits<double>::infinity()).all());
  EXPECT_EQ(adapted.Adapt(std::vector<core::Pose>{core::Pose(), core::Pose()}), core::Status::kOk);
  EXPECT_TRUE(adapted.valid());
  // one validation for file and inference: the model file's messages, as a JSON pointer
  TpHsmm bad = m;
  bad.sigma[1][1](0, 0) = -1.0;
  try {
    AdaptedModel a(bad);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("TpHsmm: /states/1/frames/1/covariance: not positive "
                                          "definite",
                                          0),
              0u)
        << e.what();
  }
  bad = m;
  bad.mixing.resize(3);
  EXPECT_THROW(AdaptedModel{bad}, std::invalid_argument);
  bad = m;
  bad.dim = 13;
  EXPECT_THROW(AdaptedModel{bad}, std::invalid_argument);
}

TEST(AdaptTest, AugmentedObservation) {
  std::mt19937 rng(45);
  const TpHsmm pose_model = test::RandomModel(2, 1, 7, rng);
  const TpHsmm phase_model = test::RandomModel(2, 1, 1, rng);
  const Eigen::VectorXd pose = test::RandomPose(rng).AsVector();
  Eigen::VectorXd xi(14), xs(8);
  EXPECT_EQ(AugmentedObservation(pose_model, pose, 0.0, xi), core::Status::kOk);
  EXPECT_TRUE(testing::CompareMatrices(xi.head(7), pose, 0.0));
  EXPECT_TRUE(testing::CompareMatrices(xi.tail(7), pose, 0.0));
  AugmentedObservation(phase_model, pose, 0.25, xs);
  EXPECT_EQ(xs(0), 0.25);
  EXPECT_TRUE(testing::CompareMatrices(xs.tail(7), pose, 0.0));
  EXPECT_EQ(AugmentedObservation(phase_model, pose, 0.0, xi), core::Status::kSizeMismatch);
}

}  // namespace
}  // namespace teleassist::hsmm

namespace teleassist::hsmm {
namespace {

/// Same adapted model, to round-off, whatever the signs of the frame quaternions.
void ExpectSameAdaptation(const AdaptedModel& a, const AdaptedModel& b) {
  constexpr double kSignTol = 1e-12;  // the same arithmetic up to the sign of E_j: round-off only
  for (int i = 0; i < a.num_states(); ++i) {
    EXPECT_TRUE(testing::CompareMatrices(a.mean(i), b.mean(i), kSignTol)) << "state " << i;
    EXPECT_TRUE(testing::CompareMatrices(a.covariance(i), b.covariance(i), kSignTol));
    for (int j = 0; j < a.num_frames(); ++j) {
      EXPECT_TRUE(testing::CompareMatrices(a.frame_mean(j, i), b.frame_mean(j, i), kSignTol));
    }
  }
}

class AdaptSignTest : public ::testing::TestWithParam<int> {};  // D_in: 7 (pose) or 1 (phase)

TEST_P(AdaptSignTest, FlippedFrameQuaternionsGiveTheSameModel) {
  std::mt19937 rng(46);
  const int din = GetParam();
  const TpHsmm m = test::RandomModel(4, 2, din, rng);
  const std::vector<core::Pose> frames = {test::RandomPose(rng), test::RandomPose(rng)};
  AdaptedModel reference(m);
  ASSERT_EQ(reference.Adapt(frames), core::Status::kOk);
  for (int flips = 1; flips < 4; ++flips) {
    std::vector<core::Pose> flipped = frames;
    for (int j = 0; j < 2; ++j) {
      if (flips & (1 << j)) flipped[j].q = -flipped[j].q;
    }
    AdaptedModel adapted(m);
    ASSERT_EQ(adapted.Adapt(flipped), core::Status::kOk);
    ExpectSameAdaptation(reference, adapted);
  }
  // the product never mixes hemispheres: every image of a state lies in the state's reference
  // hemisphere (its input quaternion for D_in = 7, frame 0's image otherwise, which is state 0's
  // canonical one or in the hemisphere of the previous state's: a path blends without q = 0)
  const int qo = din + 3;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector4d ref = din == 7
                                    ? Eigen::Vector4d(m.mu[0][i].segment<4>(3))
                                    : Eigen::Vector4d(reference.frame_mean(0, i).segment<4>(qo));
    if (din != 7 && i == 0) {
      EXPECT_EQ(core::QuatCanonical(ref), ref);
    }
    if (din != 7 && i > 0) {
      EXPECT_GE(ref.dot(reference.frame_mean(0, i - 1).segment<4>(qo)), 0.0);
    }
    for (int j = 0; j < 2; ++j) {
      EXPECT_GE(reference.frame_mean(j, i).segment<4>(qo).dot(ref), 0.0);
    }
  }
}

TEST_P(AdaptSignTest, FlippedOperatorQuaternionGivesTheSameEmissions) {
  std::mt19937 rng(47);
  const int din = GetParam();
  const TpHsmm m = test::RandomModel(4, 2, din, rng);
  AdaptedModel adapted(m);
  ASSERT_EQ(adapted.Adapt({test::RandomPose(rng), test::RandomPose(rng)}), core::Status::kOk);
  Eigen::VectorXd pose = adapted.mean(2).tail(7);
  pose.tail<4>().normalize();
  Eigen::VectorXd flipped = pose;
  flipped.tail<4>() *= -1.0;
  Eigen::VectorXd xi(m.dim), xf(m.dim);
  ASSERT_EQ(AugmentedObservation(m, pose, 0.3, xi), core::Status::kOk);
  ASSERT_EQ(AugmentedObservation(m, flipped, 0.3, xf), core::Status::kOk);
  Eigen::VectorXd log_b(4), log_f(4);
  adapted.LogEmission(xi, log_b);
  adapted.LogEmission(xf, log_f);
  EXPECT_TRUE(testing::CompareMatrices(log_b, log_f, 0.0));
  EXPECT_GT(log_b(2), -1e3);  // a real emission, not a collapsed one
  if (din == 7) {
    adapted.LogEmissionInput(xi.head(7), log_b);
    adapted.LogEmissionInput(xf.head(7), log_f);
    EXPECT_TRUE(testing::CompareMatrices(log_b, log_f, 0.0));
  }
}

INSTANTIATE_TEST_SUITE_P(InputDim, AdaptSignTest, ::testing::Values(7, 1));

TEST(AdaptTest, NonPositiveDefiniteImageIsAClearError) {
  std::mt19937 rng(48);
  const TpHsmm m = test::RandomModel(2, 1, 7, rng);
  AdaptedModel adapted(m);
  // a degenerate frame (rotation block zero): the image covariance A Σ Aᵀ is singular
  TaskFrame degenerate = MakeTaskFrame(core::Pose(), 7);
  degenerate.A.block<3, 3>(7, 7).setZero();
  EXPECT_EQ(adapted.Adapt(std::vector<TaskFrame>{degenerate}), core::Status::kNotPositiveDefinite);
  EXPECT_FALSE(adapted.valid());
  EXPECT_EQ(adapted.failed_state(), 0);
  EXPECT_EQ(adapted.failed_frame(), 0);
  const std::uint64_t generation = adapted.generation();
  EXPECT_EQ(adapted.Adapt(std::vector<TaskFrame>{MakeTaskFrame(core::Pose(), 7)}),
            core::Status::kOk);
  EXPECT_EQ(adapted.generation(), generation + 1);
  EXPECT_EQ(adapted.failed_state(), -1);
}

TEST(AdaptTest, NoInputModelIsValidForRecognition) {
  // D_in = 0: the file format accepts it, and so does inference (recognition and planning)
  std::mt19937 rng(49);
  TpHsmm m = test::RandomModel(3, 1, 1, rng);
  for (int j = 0; j < 1; ++j) {
    for (int i = 0; i < 3; ++i) {
      m.mu[j][i] = Eigen::VectorXd(m.mu[j][i].tail(7));
      m.sigma[j][i] = Eigen::MatrixXd(m.sigma[j][i].bottomRightCorner(7, 7));
    }
  }
  m.input_dim = 0;
  m.dim = 7;
  m.variable_names.erase(m.variable_names.begin());
  AdaptedModel adapted(m);
  Eigen::VectorXd xi(7), log_b(3);
  ASSERT_EQ(AugmentedObservation(m, adapted.mean(1), 0.0, xi), core::Status::kOk);
  adapted.LogEmission(xi, log_b);
  ASSERT_TRUE(log_b.allFinite());
  Eigen::Index best = -1;
  log_b.maxCoeff(&best);
  EXPECT_EQ(best, 1) << "the observation at state 1's mean is state 1's: " << log_b.transpose();
  // recognition: the online filter, from state 0 (the initial state), moves to state 1 as the
  // observations stay at state 1's mean, and its log-likelihood stays finite
  OccupancyFilter filter(m);
  ASSERT_EQ(filter.Reset(log_b), core::Status::kOk);
  EXPECT_EQ(filter.MostLikelyState(), 0);
  for (int step = 0; step < 6; ++step) ASSERT_EQ(filter.GridStep(log_b), core::Status::kOk);
  EXPECT_EQ(filter.MostLikelyState(), 1) << filter.occupancy().transpose();
  EXPECT_TRUE(std::isfinite(filter.log_likelihood()));
  // planning: from the observation alone (its most likely state first) and from the filter
  Planner planner(adapted, 20);
  PlanResult plan = planner.MakeResult();
  ASSERT_EQ(planner.Step(xi, &plan), core::Status::kOk);
  EXPECT_EQ(plan.states(0), 1);
  EXPECT_TRUE(plan.means.allFinite());
  ASSERT_EQ(planner.Step(filter, &plan), core::Status::kOk);
  EXPECT_EQ(plan.states(0), 1);
  EXPECT_EQ(plan.states(plan.states.size() - 1), 2) << "the chain ends in its last state";
  EXPECT_TRUE(plan.means.allFinite());
}

}  // namespace
}  // namespace teleassist::hsmm
