// Learning and planning on the real Baxter valve demonstrations (skipped when they are absent).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "teleassist/core/csv.hpp"
#include "teleassist/hsmm/adapt.hpp"
#include "teleassist/hsmm/demonstration_io.hpp"
#include "teleassist/hsmm/gmr.hpp"
#include "teleassist/hsmm/learn.hpp"
#include "teleassist/hsmm/plan.hpp"
#include "testing.hpp"

namespace teleassist::hsmm {
namespace {

/// The eight demonstrations through the production loader (docs/FORMATS.md).
std::vector<Demonstration> LoadValveDemos() {
  return LoadDemonstrationFolder(testing::ValveDataDir());
}

/// Learning baselines recorded on the valve data (K = 7, default options, this commit's EM):
/// what the N_p check is paired with, so that a learner that breaks (wrong E-step, M-step, init)
/// fails here. EM stops at a relative rise of 1e-6, so an implementation change that moves the
/// iterate by round-off can change the stopping iteration by one: the log-likelihood is compared
/// within 1e-6 relative (~0.1 nats), the mixing weights within 1e-3.
constexpr double kKBinsLogLikelihood = 108556.44634818738;
constexpr double kKMeansLogLikelihood = 104386.66848543983;
constexpr double kBaselineRelTol = 1e-6;
constexpr double kMixingTol = 1e-3;
const double kKBinsMixing[7] = {0.14457169154912539, 0.11956715991254688, 0.16714080690770403,
                                0.16461162044573627, 0.18729872165451775, 0.066803393487495616,
                                0.15000660604287408};

TEST(ValveTest, LearnsAndPlansToEachDemonstrationsEnd) {
  TELEASSIST_REQUIRE_VALVE_DATA();
  const std::vector<Demonstration> demos = LoadValveDemos();
  ASSERT_EQ(demos.size(), 8u);
  for (const Demonstration& d : demos) ASSERT_EQ(d.frames.size(), 2u) << d.source;

  LearnOptions options;
  options.num_states = 7;
  options.init = InitMethod::kKBins;
  LearnReport report;
  const TpHsmm model = LearnTpHsmm(demos, options, &report);
  ASSERT_GE(report.log_likelihood.size(), 2u);
  for (double ll : report.log_likelihood) ASSERT_TRUE(std::isfinite(ll));
  EXPECT_GT(report.log_likelihood.back(), report.log_likelihood.front());
  EXPECT_EQ(model.ParameterCount(), 1736);
  EXPECT_TRUE(report.states_without_segments.empty());
  // the learning baseline: log-likelihood and state usage
  EXPECT_EQ(report.stop, EmStop::kConverged);
  EXPECT_NEAR(model.training.log_likelihood, kKBinsLogLikelihood,
              kBaselineRelTol * kKBinsLogLikelihood);
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(model.mixing(i), kKBinsMixing[i], kMixingTol) << i;
  RecordProperty("em_iterations", report.iterations);
  RecordProperty("log_likelihood", std::to_string(report.log_likelihood.back()));

  // plan from every demonstration's first sample in its own frames for the demo's length, and
  // measure the distance from the planned final position to the demo's final position. The demos
  // end where the operator let go, which varies by ±15 cm, so the yardstick is a frame-blind guess:
  // the mean end point of the other seven demonstrations.
  AdaptedModel adapted(model);
  // measured worst 0.24 m (demo 4); 0.3 m bounds a failure
  // to reach the last state (the start is ≈ 0.5 m from the end)
  constexpr double kEndDistanceBound = 0.30;
  double planned_mean = 0.0, blind_mean = 0.0;
  for (size_t n = 0; n < demos.size(); ++n) {
    const Demonstration& d = demos[n];
    adapted.Adapt(d.frames);
    Planner planner(adapted, d.size());
    PlanResult plan = planner.MakeResult();
    Eigen::VectorXd xi(model.dim);
    AugmentedObservation(model, d.pose.row(0).transpose(), 0.0, xi);
    ASSERT_EQ(planner.Step(xi, &plan), core::Status::kOk);
    const Eigen::Vector3d end_planned = plan.means.row(d.size() - 1).head<3>().transpose();
    const Eigen::Vector3d end_demo = d.pose.row(d.size() - 1).head<3>().transpose();
    Eigen::Vector3d others = Eigen::Vector3d::Zero();
    for (size_t k = 0; k < demos.size(); ++k) {
      if (k != n) others += demos[k].pose.row(demos[k].size() - 1).head<3>().transpose() / 7.0;
    }
    const double dist = (end_planned - end_demo).norm();
    planned_mean += dist / 8.0;
    blind_mean += (others - end_demo).norm() / 8.0;
    EXPECT_LT(dist, kEndDistanceBound) << d.source;
    EXPECT_EQ(plan.states(d.size() - 1), model.num_states - 1) << d.source;
    for (int t = 1; t < d.size(); ++t) EXPECT_GE(plan.states(t), plan.states(t - 1)) << d.source;
    std::printf("%s: planned end %.3f m from the demo's end, frame-blind guess %.3f m\n",
                d.source.c_str(), dist, (others - end_demo).norm());
  }
  std::printf("mean: planned %.3f m, frame-blind %.3f m\n", planned_mean, blind_mean);
  EXPECT_LT(planned_mean, blind_mean);
  RecordProperty("planned_end_mean_m", std::to_string(planned_mean));
  RecordProperty("frame_blind_end_mean_m", std::to_string(blind_mean));

  // shared control: GMR at each demo's end pose predicts a pose near it (measured worst 4.2 cm,
  // demo 4; the others below 1 cm)
  constexpr double kGmrBound = 0.08;
  Gmr gmr(adapted);
  GmrResult r = gmr.MakeResult();
  for (const Demonstration& d : demos) {
    adapted.Adapt(d.frames);
    gmr.ResetContinuity();
    const Eigen::VectorXd x = d.pose.row(d.size() - 1).transpose();
    gmr.Step(x, &r);
    ASSERT_TRUE(r.valid);
    std::printf("%s: GMR at the end pose is %.4f m from it\n", d.source.c_str(),
                (r.mean.head<3>() - x.head<3>()).norm());
    EXPECT_LT((r.mean.head<3>() - x.head<3>()).norm(), kGmrBound) << d.source;
  }
}

}  // namespace
}  // namespace teleassist::hsmm

namespace teleassist::hsmm {
namespace {

// k-means initialisation on the valve data (the paper's choice) puts the first samples in a state
// whose emission is ~700 nats below a barely reachable one: a per-step rescaled E-step underflows
// there, so the learner must fall back to the log domain and still converge.
TEST(ValveTest, KMeansInitialisationConvergesToo) {
  TELEASSIST_REQUIRE_VALVE_DATA();
  LearnOptions options;
  options.num_states = 7;
  options.init = InitMethod::kKMeans;
  LearnReport report;
  const TpHsmm model = LearnTpHsmm(LoadValveDemos(), options, &report);
  ASSERT_GE(report.log_likelihood.size(), 2u);
  for (double ll : report.log_likelihood) ASSERT_TRUE(std::isfinite(ll));
  EXPECT_GT(report.log_likelihood.back(), report.log_likelihood.front());
  EXPECT_EQ(model.ParameterCount(), 1736);
  EXPECT_EQ(report.stop, EmStop::kConverged);
  EXPECT_NEAR(model.training.log_likelihood, kKMeansLogLikelihood,
              kBaselineRelTol * kKMeansLogLikelihood);
  // the documented reason for the k-bins default (LearnOptions::init, docs/FORMATS.md): k-means
  // leaves a state that no demonstration visits (mixing weight 0) and a lower log-likelihood
  ASSERT_FALSE(report.states_without_segments.empty());
  EXPECT_EQ(model.mixing(report.states_without_segments.front()), 0.0);
  LearnOptions kbins = options;
  kbins.init = InitMethod::kKBins;
  LearnReport kbins_report;
  const TpHsmm kbins_model = LearnTpHsmm(LoadValveDemos(), kbins, &kbins_report);
  EXPECT_TRUE(kbins_report.states_without_segments.empty());
  EXPECT_GT((kbins_model.mixing.array() > 0.01).count(), 6);  // every state used
  EXPECT_GT(kbins_model.training.log_likelihood, model.training.log_likelihood + 1000.0);
}

}  // namespace
}  // namespace teleassist::hsmm
