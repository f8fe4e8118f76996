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

// GMR with relevance weighting, with responsibilities under the adapted output, and with given
// responsibilities, on the fixed-size paths (two and three frames) and the dynamic one (five): per
// tick, with and without the Jacobian, across re-adaptations (which refresh the caches and the
// adapted-output Gaussians).
TEST(NoAllocTest, GmrOptions) {
  for (const int P : {2, 3, 5}) {
    std::mt19937 rng(120 + P);
    const TpHsmm m = test::RandomModel(5, P, 7, rng);
    AdaptedModel adapted(m);
    GmrOptions relevance;
    relevance.weighting = FrameWeighting::kRelevance;
    GmrOptions output = relevance;
    output.responsibility = GmrOptions::Responsibility::kAdaptedOutput;
    Gmr gmr_relevance(adapted, relevance), gmr_output(adapted, output);
    GmrResult a = gmr_relevance.MakeResult(), b = gmr_output.MakeResult();
    GmrResult c = gmr_relevance.MakeResult();
    // the phase layout (D_in = 1, the virtual fixture's) weighted too
    const TpHsmm phase_model = test::RandomModel(5, P, 1, rng);
    AdaptedModel phase_adapted(phase_model);
    Gmr gmr_phase(phase_adapted, relevance);
    GmrResult p = gmr_phase.MakeResult();
    const Eigen::VectorXd s_in = Eigen::VectorXd::Constant(1, 0.3);
    std::vector<core::Pose> frames, moved;
    for (int j = 0; j < P; ++j) {
      frames.push_back(test::RandomPose(rng));
      moved.push_back(test::RandomPose(rng));
    }
    const Eigen::VectorXd x = adapted.mean(1).head(7);
    Eigen::VectorXd h(5), sparse(5);
    h << 0.1, 0.3, 0.25, 0.15, 0.2;
    sparse << 0.0, 0.7, 0.3, 0.0, 0.0;
    core::Status s_adapt = core::Status::kOk, s_a = core::Status::kOk, s_b = core::Status::kOk;
    core::Status s_c = core::Status::kOk, s_d = core::Status::kOk;
    core::Status s_phase = core::Status::kOk, s_phase_given = core::Status::kOk;
    core::Status s_phase_adapt = core::Status::kOk;
    const long n = CountAllocations([&] {
      for (int tick = 0; tick < 200; ++tick) {
        if (tick % 50 == 0) {
          s_adapt = adapted.Adapt(tick % 100 == 0 ? frames : moved);
          s_phase_adapt = phase_adapted.Adapt(tick % 100 == 0 ? moved : frames);
        }
        const bool jac = tick % 2 == 0;
        gmr_relevance.set_compute_jacobian(jac);
        gmr_output.set_compute_jacobian(jac);
        s_a = gmr_relevance.Step(x, &a);
        s_b = gmr_output.Step(x, &b);
        s_c = gmr_relevance.Step(x, tick % 3 == 0 ? sparse : h, &c);
        s_d = gmr_output.Step(x, h, &b);
        gmr_phase.set_compute_jacobian(jac);
        s_phase = gmr_phase.StepPhase(0.01 * (tick % 100), &p);
        s_phase_given = gmr_phase.Step(s_in, sparse, &p);
      }
    });
    EXPECT_EQ(n, 0) << "P = " << P;
    EXPECT_EQ(s_adapt, core::Status::kOk);
    EXPECT_EQ(s_a, core::Status::kOk);
    EXPECT_EQ(s_b, core::Status::kOk);
    EXPECT_EQ(s_c, core::Status::kOk);
    EXPECT_EQ(s_d, core::Status::kOk);
    EXPECT_EQ(s_phase_adapt, core::Status::kOk);
    EXPECT_EQ(s_phase, core::Status::kOk);
    EXPECT_EQ(s_phase_given, core::Status::kOk);
  }
}

}  // namespace
}  // namespace teleassist::hsmm
