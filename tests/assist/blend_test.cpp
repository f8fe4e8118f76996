// Linear blending arbitration (policies/blend.cpp): the documented mix of the operator's pose and
// the GMR prediction, with α from the confidence.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>

#include "../hsmm/random_model.hpp"
#include "policy_test_util.hpp"
#include "teleassist/core/error.hpp"
#include "teleassist/hsmm/adapt.hpp"
#include "teleassist/hsmm/gmr.hpp"
#include "testing.hpp"

namespace teleassist::assist {
namespace {

// the policy and the test run the same GMR and the same few products of 3- and 4-vectors
constexpr double kTol = 1e-12;

struct Scene {
  TaskModel task;
  PolicyContext context;
  PolicyInput in;
  Scene() {
    std::mt19937 rng(7);
    task.model = std::make_shared<const hsmm::TpHsmm>(hsmm::test::RandomModel(2, 1, 7, rng));
    task.adapted = std::make_unique<hsmm::AdaptedModel>(*task.model);
    task.filter_started = true;
    task.belief.occupancy = Eigen::Vector2d(0.5, 0.5);
    context.tasks = {&task};
    context.direct_covariance = Matrix7d::Identity() * 2.5e-5;
    in.dt = 1e-3;
    in.task = &task;
    in.command.valid = true;
    const Eigen::VectorXd& mu0 = task.model->mu[0][0];
    in.command.X.p = mu0.head<3>() + Eigen::Vector3d(0.02, -0.01, 0.03);
    in.command.X.q = core::QuatMultiply(core::QuatExp(Eigen::Vector3d(0.05, 0.0, -0.04)),
                                        core::Quat4(mu0.segment<4>(3)));
    in.command.V << 0.1, -0.05, 0.02, 0.3, -0.1, 0.2;
  }
  // the prediction as the policy documents it: GMR on the operator's pose and its twist
  void Predict(Vector7d* mu, Vector6d* V) const {
    hsmm::Gmr gmr(*task.adapted);
    hsmm::GmrResult r = gmr.MakeResult();
    const Vector7d x = in.command.X.AsVector();
    EXPECT_EQ(gmr.Step(x, &r), core::Status::kOk);
    *mu = r.mean;
    *V = MeanTwist(r.jacobian, x.tail<4>(), in.command.V, r.mean);
  }
};

TEST(BlendTest, AlphaZeroGivesTheOperatorsPoseExactly) {
  for (const std::string& options : {std::string("{alpha_max: 0}"), std::string("")}) {
    Scene setup;
    setup.task.belief.occupancy = Eigen::Vector2d(0.6, 0.4);
    if (options.empty()) setup.task.belief.occupancy << 0.5, 0.5;  // c = c_lo: α = 0
    auto blend = test::MakePolicy("blend", setup.context, options);
    PolicyOutput out;
    ASSERT_EQ(blend->Step(setup.in, &out), core::Status::kOk);
    EXPECT_EQ(out.alpha, 0.0);
    for (int i = 0; i < 3; ++i) EXPECT_EQ(out.mu(i), setup.in.command.X.p(i));
    for (int i = 0; i < 4; ++i) EXPECT_EQ(out.mu(3 + i), setup.in.command.X.q(i));
    for (int i = 0; i < 6; ++i) EXPECT_EQ(out.V_ff(i), setup.in.command.V(i));
    EXPECT_EQ(out.Sigma, setup.context.direct_covariance);
    EXPECT_EQ(out.kind, ReferenceKind::kPose);
    EXPECT_EQ(out.gripper, -1);
  }
}

TEST(BlendTest, FullConfidenceGivesTheDocumentedMix) {
  Scene setup;
  setup.task.belief.occupancy = Eigen::Vector2d(1.0, 0.0);  // c = 1 ≥ c_hi: α = α_max = 0.8
  auto blend = test::MakePolicy("blend", setup.context);
  PolicyOutput out;
  ASSERT_EQ(blend->Step(setup.in, &out), core::Status::kOk);
  EXPECT_EQ(out.alpha, 0.8);
  Vector7d pred;
  Vector6d V_pred;
  setup.Predict(&pred, &V_pred);
  const core::Pose& X = setup.in.command.X;
  EXPECT_TRUE(testing::CompareMatrices(out.mu.head<3>(), 0.2 * X.p + 0.8 * pred.head<3>(), kTol));
  // slerp: the rotation from the operator to the mix is 0.8 of the one to the prediction, about
  // the same axis
  const core::Quat4 q_pred = core::QuatSameHemisphere(pred.tail<4>(), X.q);
  const Eigen::Vector3d full = core::QuatLog(core::QuatMultiply(q_pred, core::QuatConjugate(X.q)));
  const Eigen::Vector3d part =
      core::QuatLog(core::QuatMultiply(out.mu.tail<4>(), core::QuatConjugate(X.q)));
  EXPECT_TRUE(testing::CompareMatrices(part, 0.8 * full, kTol));
  EXPECT_NEAR(out.mu.tail<4>().norm(), 1.0, kTol);
  EXPECT_GT(full.norm(), 0.05);  // the case is not trivial: the prediction turns the hand
  EXPECT_TRUE(testing::CompareMatrices(out.V_ff, 0.2 * setup.in.command.V + 0.8 * V_pred, kTol));
  EXPECT_EQ(out.Sigma, setup.context.direct_covariance);
}

TEST(BlendTest, AlphaRisesLinearlyBetweenTheConfidenceBounds) {
  Scene setup;
  auto blend = test::MakePolicy("blend", setup.context, "{alpha_max: 0.6, c_lo: 0.4, c_hi: 0.8}");
  PolicyOutput out;
  for (const double c : {0.3, 0.4, 0.5, 0.7, 0.8, 0.95}) {
    setup.task.belief.occupancy << c, 1.0 - c;
    const double top = std::max(c, 1.0 - c);
    ASSERT_EQ(blend->Step(setup.in, &out), core::Status::kOk);
    EXPECT_NEAR(out.alpha, 0.6 * std::clamp((top - 0.4) / 0.4, 0.0, 1.0), 1e-15) << c;
  }
  // a filter that has not started: no confidence
  setup.task.filter_started = false;
  ASSERT_EQ(blend->Step(setup.in, &out), core::Status::kOk);
  EXPECT_EQ(out.alpha, 0.0);
}

TEST(BlendTest, CovarianceConfidenceComparesTheSpreads) {
  Scene setup;
  auto blend = test::MakePolicy("blend", setup.context,
                                "{confidence: covariance, alpha_max: 1, c_lo: 0, c_hi: 1}");
  PolicyOutput out;
  ASSERT_EQ(blend->Step(setup.in, &out), core::Status::kOk);
  hsmm::Gmr gmr(*setup.task.adapted);
  hsmm::GmrResult r = gmr.MakeResult();
  ASSERT_EQ(gmr.Step(setup.in.command.X.AsVector(), &r), core::Status::kOk);
  const double d = 3 * 2.5e-5, g = r.covariance.topLeftCorner<3, 3>().trace();
  EXPECT_NEAR(out.alpha, d / (d + g), 1e-15);
}

TEST(BlendTest, BadOptionsNameTheKey) {
  Scene setup;
  EXPECT_THAT([&] { test::MakePolicy("blend", setup.context, "{c_lo: 0.9, c_hi: 0.5}"); },
              ::testing::ThrowsMessage<core::ConfigError>(
                  ::testing::HasSubstr("must be finite and above c_lo")));
  EXPECT_THAT([&] { test::MakePolicy("blend", setup.context, "{alpha_max: 1.5}"); },
              ::testing::ThrowsMessage<core::ConfigError>(::testing::HasSubstr("alpha_max")));
  TaskModel empty;
  PolicyContext none;
  none.tasks = {&empty};
  EXPECT_THAT([&] { test::MakePolicy("blend", none); },
              ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("pose-input")));
}

}  // namespace
}  // namespace teleassist::assist
