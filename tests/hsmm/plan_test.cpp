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

}  // namespace
}  // namespace teleassist::hsmm
