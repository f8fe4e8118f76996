// TP-HSMM hot paths: GMR query (K = 7, D = 14, P = 2), adaptation, a 200-step plan with
// s_max ≈ 100, one occupancy-filter step, and EM on the eight valve demonstrations.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <random>
#include <string>

#include "../gauss/random_spd.hpp"
#include "teleassist/core/csv.hpp"
#include "teleassist/hsmm/adapt.hpp"
#include "teleassist/hsmm/demonstration_io.hpp"
#include "teleassist/hsmm/forward.hpp"
#include "teleassist/hsmm/gmr.hpp"
#include "teleassist/hsmm/learn.hpp"
#include "teleassist/hsmm/plan.hpp"
#include "teleassist/hsmm/support.hpp"

namespace {

using namespace teleassist;  // NOLINT

Eigen::MatrixXd RandomSpd(int d, std::mt19937& rng) { return gauss::test::RandomSpd(d, 0.05, rng); }

/// A valve-sized model (K = 7, P = 2, D = 14), left-right, durations ≈ 30 steps, s_max = 100.
hsmm::TpHsmm ValveSizedModel() {
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  hsmm::TpHsmm m;
  m.num_states = 7;
  m.num_frames = 2;
  m.input_dim = 7;
  m.dim = 14;
  m.variable_names = {"x",  "y",  "z",  "qw",  "qx",  "qy",  "qz",
                      "ox", "oy", "oz", "oqw", "oqx", "oqy", "oqz"};
  m.mu.assign(2, std::vector<Eigen::VectorXd>(7));
  m.sigma.assign(2, std::vector<Eigen::MatrixXd>(7));
  for (int j = 0; j < 2; ++j) {
    for (int i = 0; i < 7; ++i) {
      Eigen::VectorXd mu(14);
      for (int k = 0; k < 14; ++k) mu(k) = 0.2 * n(rng);
      mu.segment<4>(3) =
          (Eigen::Vector4d(0.9, 0.2, -0.3, 0.2) + 0.05 * mu.segment<4>(3)).normalized();
      mu.tail<4>().normalize();
      m.mu[j][i] = mu;
      m.sigma[j][i] = RandomSpd(14, rng);
    }
  }
  m.initial = Eigen::VectorXd::Zero(7);
  m.initial(0) = 1.0;
  m.mixing = Eigen::VectorXd::Constant(7, 1.0 / 7.0);
  m.transition = Eigen::MatrixXd::Zero(7, 7);
  for (int i = 0; i < 6; ++i) m.transition(i, i + 1) = 1.0;
  m.duration_mean = Eigen::VectorXd::Constant(7, 28.0);
  m.duration_std = Eigen::VectorXd::Constant(7, 8.0);
  m.s_max = 100;
  return m;
}

std::vector<core::Pose> TwoFrames() {
  core::Pose a, b;
  a.p = Eigen::Vector3d(0.4, -1.1, 0.25);
  a.q = core::Quat4(0.0, 0.0, 0.7, -0.7).normalized();
  b.p = Eigen::Vector3d(0.77, -1.09, 0.26);
  b.q = core::Quat4(0.73, 0.68, 0.03, 0.06).normalized();
  return {a, b};
}

std::filesystem::path ValveDir() {
  return std::filesystem::path(TELEASSIST_SHARED_DIR) / "data" / "baxter_valve";
}

bool HaveValve() { return std::filesystem::exists(ValveDir() / "frames.csv"); }

/// The eight valve demonstrations through the production loader.
const std::vector<hsmm::Demonstration>& ValveDemos() {
  static const std::vector<hsmm::Demonstration> demos = hsmm::LoadDemonstrationFolder(ValveDir());
  return demos;
}

/// The model the benchmarks run on: learned from the valve demonstrations (K = 7, the default
/// options) when they are present, the valve-sized random model otherwise.
const hsmm::TpHsmm& BenchModel() {
  static const hsmm::TpHsmm model = [] {
    if (!HaveValve()) return ValveSizedModel();
    hsmm::LearnOptions options;
    options.num_states = 7;
    return hsmm::LearnTpHsmm(ValveDemos(), options);
  }();
  return model;
}

std::vector<core::Pose> BenchFrames() { return HaveValve() ? ValveDemos()[2].frames : TwoFrames(); }

void BM_GmrQuery(benchmark::State& state) {
  const hsmm::TpHsmm& m = BenchModel();
  hsmm::AdaptedModel adapted(m);
  adapted.Adapt(BenchFrames());
  hsmm::GmrOptions options;
  options.compute_jacobian = state.range(0) != 0;
  hsmm::Gmr gmr(adapted, options);
  hsmm::GmrResult r = gmr.MakeResult();
  Eigen::VectorXd x = adapted.frame_mean(0, 3).head(7);
  for (auto _ : state) {
    gmr.Step(x, &r);
    benchmark::DoNotOptimize(r.mean.data());
  }
}
BENCHMARK(BM_GmrQuery)->Arg(0)->Arg(1)->ArgName("jacobian");

// the support check of one input (hsmm/support.hpp) next to the GMR query above (same model,
// frames and input); range 1 also refreshes the factors after a re-adaptation each time
void BM_SupportCheck(benchmark::State& state) {
  const hsmm::TpHsmm& m = BenchModel();
  hsmm::AdaptedModel adapted(m);
  const std::vector<core::Pose> frames = BenchFrames();
  adapted.Adapt(frames);
  hsmm::SupportChecker support(adapted);
  hsmm::SupportCheck check;
  const Eigen::VectorXd x = adapted.frame_mean(0, 3).head(7);
  for (auto _ : state) {
    if (state.range(0) != 0) adapted.Adapt(frames);
    support.Step(x, &check);
    benchmark::DoNotOptimize(check.min_mahalanobis);
  }
}
BENCHMARK(BM_SupportCheck)->Arg(0)->Arg(1)->ArgName("readapt");

void BM_Adapt(benchmark::State& state) {
  const hsmm::TpHsmm& m = BenchModel();
  hsmm::AdaptedModel adapted(m);
  hsmm::Gmr gmr(adapted);
  hsmm::GmrResult r = gmr.MakeResult();
  const std::vector<core::Pose> frames = BenchFrames();
  const Eigen::VectorXd x = adapted.frame_mean(0, 3).head(7);
  for (auto _ : state) {
    adapted.Adapt(frames);
    gmr.Step(x, &r);  // what a tick with moving objects costs: adaptation, cache refresh, query
    benchmark::DoNotOptimize(adapted.mean(0).data());
  }
}
BENCHMARK(BM_Adapt);

void BM_Plan200(benchmark::State& state) {
  const hsmm::TpHsmm& m = BenchModel();
  hsmm::AdaptedModel adapted(m);
  adapted.Adapt(BenchFrames());
  hsmm::Planner planner(adapted, 200);
  hsmm::PlanResult plan = planner.MakeResult();
  const Eigen::VectorXd xi = adapted.mean(0);
  for (auto _ : state) {
    planner.Step(xi, &plan);
    benchmark::DoNotOptimize(plan.means.data());
  }
}
BENCHMARK(BM_Plan200);

void BM_OccupancyStep(benchmark::State& state) {
  const hsmm::TpHsmm& m = BenchModel();
  hsmm::AdaptedModel adapted(m);
  adapted.Adapt(BenchFrames());
  hsmm::OccupancyFilter filter(m);
  const Eigen::VectorXd xi = adapted.mean(2);
  filter.Reset(adapted, xi);
  for (auto _ : state) {
    filter.GridStep(adapted, xi);  // emissions of 7 states in 14-D plus the lattice update
    benchmark::DoNotOptimize(filter.occupancy().data());
  }
}
BENCHMARK(BM_OccupancyStep);

void BM_EmValve(benchmark::State& state) {
  if (!HaveValve()) {
    state.SkipWithError("valve demonstrations absent");
    return;
  }
  const std::vector<hsmm::Demonstration>& demos = ValveDemos();
  hsmm::LearnOptions options;
  options.num_states = 7;
  hsmm::LearnReport report;
  for (auto _ : state) {
    const hsmm::TpHsmm m = hsmm::LearnTpHsmm(demos, options, &report);
    benchmark::DoNotOptimize(m.mu[0][0].data());
  }
  state.counters["em_iterations"] = report.iterations;
}
BENCHMARK(BM_EmValve)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
