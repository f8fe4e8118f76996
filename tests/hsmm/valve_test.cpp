// Learning and planning on the real Baxter valve demonstrations (skipped when they are absent).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "teleassist/core/csv.hpp"
#include "teleassist/hsmm/adapt.hpp"
#include "teleassist/hsmm/gmr.hpp"
#include "teleassist/hsmm/learn.hpp"
#include "teleassist/hsmm/plan.hpp"
#include "testing.hpp"

namespace teleassist::hsmm {
namespace {

/// The eight demonstrations, read with a minimal local reader (columns of the data README).
std::vector<Demonstration> LoadValveDemos() {
  const std::filesystem::path dir = testing::ValveDataDir();
  const core::CsvTable frames = core::ReadCsv(dir / "frames.csv");
  std::vector<Demonstration> demos;
  for (int n = 1; n <= 8; ++n) {
    const std::string file = "demo_" + std::to_string(n) + ".csv";
    const core::CsvTable table = core::ReadCsv(dir / file);
    Demonstration demo;
    demo.source = file;
    demo.t = table.Column("t");
    demo.pose.resize(table.values.rows(), 7);
    const char* names[7] = {"x", "y", "z", "qw", "qx", "qy", "qz"};
    for (int c = 0; c < 7; ++c) demo.pose.col(c) = table.Column(names[c]);
    for (int f = 1; f <= 2; ++f) {
      for (Eigen::Index r = 0; r < frames.values.rows(); ++r) {
        if (frames.values(r, frames.ColumnIndex("demo")) != n ||
            frames.values(r, frames.ColumnIndex("frame")) != f) {
          continue;
        }
        core::Pose X;
        for (int c = 0; c < 3; ++c) X.p(c) = frames.values(r, frames.ColumnIndex(names[c]));
        for (int c = 0; c < 4; ++c) X.q(c) = frames.values(r, frames.ColumnIndex(names[3 + c]));
        demo.frames.push_back(X);
      }
    }
    demos.push_back(demo);
  }
  return demos;
}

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
    Planner planner(model, d.size());
    PlanResult plan = planner.MakeResult();
    Eigen::VectorXd xi(model.dim);
    AugmentedObservation(model, d.pose.row(0).transpose(), 0.0, xi);
    planner.Plan(adapted, xi, &plan);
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
  Gmr gmr(model);
  GmrResult r = gmr.MakeResult();
  for (const Demonstration& d : demos) {
    adapted.Adapt(d.frames);
    gmr.Update(adapted);
    gmr.ResetContinuity();
    const Eigen::VectorXd x = d.pose.row(d.size() - 1).transpose();
    gmr.Predict(x, &r);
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
}

}  // namespace
}  // namespace teleassist::hsmm
