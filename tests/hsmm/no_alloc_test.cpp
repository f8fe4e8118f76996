// The online pieces of the TP-HSMM run without touching the heap: adaptation when frames change,
// emissions and the filter tick at control rate, GMR per tick (with and without the Jacobian, and
// the cache refresh after a re-adaptation), the planner per re-plan. Allocations are counted
// by tests/testing/malloc_counter.hpp.

#include <gtest/gtest.h>

#include <cstddef>
#include <random>
#include <vector>

#include "malloc_counter.hpp"
#include "random_model.hpp"
#include "teleassist/hsmm/adapt.hpp"
#include "teleassist/hsmm/forward.hpp"
#include "teleassist/hsmm/gmr.hpp"
#include "teleassist/hsmm/plan.hpp"
#include "teleassist/hsmm/support.hpp"

namespace teleassist::hsmm {
namespace {

using ::teleassist::testing::CountAllocations;

TEST(NoAllocTest, OnlinePieces) {
  for (const int din : {7, 1}) {
    std::mt19937 rng(110 + din);
    TpHsmm m = test::RandomModel(5, 2, din, rng);
    m.s_max = 40;
    AdaptedModel adapted(m);
    OccupancyFilter filter(m);
    Gmr gmr(adapted);
    GmrOptions copies;  // every (frame, state) a copy frame: the output-marginal path
    copies.copy_regularization = 1e3;
    Gmr gmr_copy(adapted, copies);
    GmrResult g_copy = gmr_copy.MakeResult();
    SupportChecker support(adapted);
    SupportCheck check;
    core::Status s_support = core::Status::kOk, s_copy = core::Status::kOk;
    Planner planner(adapted, 50);
    GmrResult g = gmr.MakeResult();
    PlanResult plan = planner.MakeResult();
    FilterInput in = filter.MakeInput();
    FilterOutput out = filter.MakeOutput();
    const std::vector<core::Pose> frames = {test::RandomPose(rng), test::RandomPose(rng)};
    std::vector<core::Pose> flipped = frames;
    flipped[1].q = -flipped[1].q;
    Eigen::VectorXd xi(m.dim);
    const Eigen::VectorXd pose = test::RandomPose(rng).AsVector();
    const Eigen::VectorXd x = adapted.mean(1).head(din);
    ASSERT_EQ(AugmentedObservation(m, pose, 0.2, xi), core::Status::kOk);
    adapted.LogEmission(xi, in.log_emission);
    ASSERT_EQ(filter.Reset(in.log_emission, m.mixing), core::Status::kOk);
    core::Status s_adapt = core::Status::kOk, s_gmr = core::Status::kOk;
    core::Status s_plan = core::Status::kOk, s_plan2 = core::Status::kOk;
    const long n = CountAllocations([&] {
      for (int tick = 0; tick < 300; ++tick) {
        if (tick % 100 == 0) {
          s_adapt = adapted.Adapt(tick % 200 == 0 ? frames : flipped);  // the frames move
        }
        AugmentedObservation(m, pose, 0.2, xi);
        adapted.LogEmission(xi, in.log_emission);
        in.elapsed_s = 0.001;
        filter.Step(in, &out);
        gmr.set_compute_jacobian(tick % 2 == 0);
        s_gmr = gmr.Step(x, &g);
        s_copy = gmr_copy.Step(x, &g_copy);
        s_support = support.Step(x, &check);
        if (tick % 50 == 0) {
          s_plan = planner.Step(filter, &plan);
          s_plan2 = planner.Step(xi, &plan);
        }
      }
      adapted.Adapt(std::vector<core::Pose>{});  // a failing re-plan setter: status, no heap
      gmr.Step(x, &g);
      support.Step(x, &check);
    });
    EXPECT_EQ(n, 0) << "D_in = " << din;
    EXPECT_EQ(s_adapt, core::Status::kOk);
    EXPECT_EQ(s_gmr, core::Status::kOk);
    EXPECT_EQ(s_copy, core::Status::kOk);
    EXPECT_EQ(s_support, core::Status::kOk);
    EXPECT_EQ(s_plan, core::Status::kOk);
    EXPECT_EQ(s_plan2, core::Status::kOk);
  }
}

}  // namespace
}  // namespace teleassist::hsmm
