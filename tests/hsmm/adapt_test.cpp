#include "teleassist/hsmm/adapt.hpp"

#include <gtest/gtest.h>

#include <random>

#include "random_model.hpp"
#include "teleassist/gauss/gaussian.hpp"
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
      const TaskFrame f = MakeTaskFrame(frames[j], 7);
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
  try {
    adapted.Adapt(std::vector<core::Pose>{core::Pose()});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "AdaptedModel::Adapt(): got 1 frames, expected P = 2");
  }
  TpHsmm bad = m;
  bad.sigma[1][1](0, 0) = -1.0;
  try {
    AdaptedModel a(bad);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "TpHsmm: sigma[1][1] is not positive definite");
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
  AugmentedObservation(pose_model, pose, 0.0, xi);
  EXPECT_TRUE(testing::CompareMatrices(xi.head(7), pose, 0.0));
  EXPECT_TRUE(testing::CompareMatrices(xi.tail(7), pose, 0.0));
  AugmentedObservation(phase_model, pose, 0.25, xs);
  EXPECT_EQ(xs(0), 0.25);
  EXPECT_TRUE(testing::CompareMatrices(xs.tail(7), pose, 0.0));
  EXPECT_THROW(AugmentedObservation(phase_model, pose, 0.0, xi), std::invalid_argument);
}

}  // namespace
}  // namespace teleassist::hsmm
