#include "teleassist/hsmm/plan.hpp"

#include <gtest/gtest.h>

#include <random>

#include "random_model.hpp"
#include "teleassist/hsmm/adapt.hpp"
#include "testing.hpp"

namespace teleassist::hsmm {
namespace {

TEST(PlanTest, NarrowDurationsGiveTheStepwiseSequence) {
  std::mt19937 rng(81);
  TpHsmm m = test::RandomModel(3, 1, 7, rng, 1.0, 0.01);
  m.duration_mean = Eigen::Vector3d(4.0, 6.0, 5.0);
  m.duration_std = Eigen::Vector3d::Constant(0.3);  // p_i(μ_i) > 0.9
  m.s_max = 12;
  AdaptedModel adapted(m);
  const core::Pose X = test::RandomPose(rng);
  adapted.Adapt(std::vector<core::Pose>{X});
  Planner planner(adapted, 20);
  PlanResult plan = planner.MakeResult();
  ASSERT_EQ(planner.Step(adapted.mean(0), &plan),
            core::Status::kOk);  // observed exactly at state 0
  Eigen::VectorXi expected(20);
  expected << 0, 0, 0, 0, 1, 1, 1, 1, 1, 1, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2;
  EXPECT_EQ(plan.states, expected);
  Eigen::Vector4d previous(1.0, 0.0, 0.0, 0.0);  // the first quaternion gets w >= 0
  for (int t = 0; t < 20; ++t) {
    const int z = expected(t);
    Eigen::VectorXd out = adapted.mean(z).tail(7);
    out.tail<4>().normalize();
    if (out.tail<4>().dot(previous) < 0) out.tail<4>() *= -1.0;
    previous = out.tail<4>();
    EXPECT_TRUE(testing::CompareMatrices(plan.means.row(t).transpose(), out, 1e-12));
    EXPECT_TRUE(testing::CompareMatrices(plan.covariances[t],
                                         adapted.covariance(z).bottomRightCorner(7, 7), 0.0));
    EXPECT_NEAR(plan.occupancy.col(t).sum(), 1.0, 1e-12);
  }
}

TEST(PlanTest, FromFilterKeepsElapsedDuration) {
  std::mt19937 rng(82);
  TpHsmm m = test::RandomModel(3, 1, 7, rng, 1.0, 0.01);
  m.duration_mean = Eigen::Vector3d(4.0, 6.0, 5.0);
  m.duration_std = Eigen::Vector3d::Constant(0.3);
  m.s_max = 12;
  AdaptedModel adapted(m);
  OccupancyFilter filter(m);
  filter.Reset(adapted, adapted.mean(0));
  filter.GridStep(adapted, adapted.mean(0));
  filter.GridStep(adapted, adapted.mean(0));  // three steps spent in state 0
  Planner planner(adapted, 6);
  PlanResult plan = planner.MakeResult();
  ASSERT_EQ(planner.Step(filter, &plan), core::Status::kOk);
  Eigen::VectorXi expected(6);
  // row 0 is the current (third) step of state 0; its 4-step duration leaves one more step
  expected << 0, 0, 1, 1, 1, 1;
  EXPECT_EQ(plan.states, expected);
  EXPECT_THROW(Planner(adapted, 0), std::invalid_argument);
}

// the plan's duration-only forward (Eq. 10 with emission 1, sparse, negligible entries dropped)
// against the filter's dense prediction of the same lattice, on a valve-sized model whose
// durations spread over the whole s_max window
TEST(PlanTest, OccupancyEqualsTheDenseForward) {
  std::mt19937 rng(83);
  TpHsmm m = test::RandomModel(7, 2, 7, rng, 0.3, 0.05);
  m.duration_mean = Eigen::VectorXd::LinSpaced(7, 12.0, 30.0);
  m.duration_std = Eigen::VectorXd::LinSpaced(7, 2.0, 8.0);
  m.s_max = 60;
  AdaptedModel adapted(m);
  adapted.Adapt(std::vector<core::Pose>{test::RandomPose(rng), test::RandomPose(rng)});
  OccupancyFilter filter(m);
  ASSERT_EQ(filter.Reset(adapted, adapted.mean(1)), core::Status::kOk);
  const int horizon = 200;
  Planner planner(adapted, horizon);
  PlanResult plan = planner.MakeResult();
  ASSERT_EQ(planner.Step(filter, &plan), core::Status::kOk);
  double worst = 0.0;
  for (int t = 0; t < horizon; ++t) {
    if (t > 0) filter.Predict();
    worst = std::max(worst, (plan.occupancy.col(t) - filter.occupancy()).cwiseAbs().maxCoeff());
    Eigen::Index z = 0;
    filter.occupancy().maxCoeff(&z);
    EXPECT_EQ(plan.states(t), z) << "t = " << t;
  }
  // dropped entries (< 1e-18 each) and summation order: far below any occupancy that matters
  EXPECT_LT(worst, 1e-14);
  // the chain ran through: the last state holds the mass at the end
  EXPECT_EQ(plan.states(horizon - 1), 6);
}

}  // namespace
}  // namespace teleassist::hsmm
