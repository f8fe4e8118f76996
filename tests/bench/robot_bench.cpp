// Benchmarks of module robot (run on demand): build/<dir>/tests/bench/robot_bench
#include <benchmark/benchmark.h>

#include <filesystem>

#include "teleassist/robot/arm_description.hpp"
#include "teleassist/robot/dh.hpp"
#include "teleassist/robot/workcell.hpp"

namespace {

const std::filesystem::path kSource(TELEASSIST_SOURCE_DIR);

void BM_LoadArmUrdf(benchmark::State& state) {
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        teleassist::robot::LoadArmUrdf(kSource / "models" / "baxter" / "baxter_arm.urdf"));
  }
}
BENCHMARK(BM_LoadArmUrdf)->Unit(benchmark::kMicrosecond);

void BM_ComposeWorkcell(benchmark::State& state) {
  const teleassist::robot::ComposeOptions options =
      teleassist::robot::ComposeOptions::Defaults(kSource);
  for (auto _ : state) benchmark::DoNotOptimize(teleassist::robot::ComposeWorkcell(options));
}
BENCHMARK(BM_ComposeWorkcell)->Unit(benchmark::kMillisecond);

void BM_DhForwardKinematics(benchmark::State& state) {
  const std::vector<teleassist::robot::DhRow> table = teleassist::robot::BaxterDhTable();
  Eigen::VectorXd q = Eigen::VectorXd::Constant(7, 0.3);
  for (auto _ : state) {
    benchmark::DoNotOptimize(teleassist::robot::DhForwardKinematics(table, q));
    q(0) += 1e-9;
  }
}
BENCHMARK(BM_DhForwardKinematics);

}  // namespace

BENCHMARK_MAIN();
