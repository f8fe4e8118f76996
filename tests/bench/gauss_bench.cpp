// Gaussian primitives at the model's size (D = 14).
#include <benchmark/benchmark.h>

#include <random>

#include "teleassist/gauss/gaussian.hpp"

namespace {

using teleassist::gauss::Gaussian;

Gaussian RandomGaussian(int d, std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::MatrixXd M(d, d);
  for (int r = 0; r < d; ++r)
    for (int c = 0; c < d; ++c) M(r, c) = n(rng);
  Eigen::MatrixXd S = M * M.transpose() + d * Eigen::MatrixXd::Identity(d, d);
  Eigen::VectorXd mu(d);
  for (int k = 0; k < d; ++k) mu(k) = n(rng);
  return Gaussian(mu, S);
}

void BM_LogDensity14(benchmark::State& state) {
  std::mt19937 rng(1);
  const Gaussian g = RandomGaussian(14, rng);
  const Eigen::VectorXd x = Eigen::VectorXd::Ones(14);
  for (auto _ : state) benchmark::DoNotOptimize(g.LogDensity(x));
}
BENCHMARK(BM_LogDensity14);

void BM_Product14x2(benchmark::State& state) {
  std::mt19937 rng(2);
  const std::vector<Gaussian> f = {RandomGaussian(14, rng), RandomGaussian(14, rng)};
  for (auto _ : state) benchmark::DoNotOptimize(teleassist::gauss::Product(f));
}
BENCHMARK(BM_Product14x2);

void BM_Condition14on7(benchmark::State& state) {
  std::mt19937 rng(3);
  const Gaussian g = RandomGaussian(14, rng);
  const Eigen::VectorXd x = Eigen::VectorXd::Ones(7);
  for (auto _ : state) benchmark::DoNotOptimize(teleassist::gauss::Condition(g, 7, x));
}
BENCHMARK(BM_Condition14on7);

}  // namespace

BENCHMARK_MAIN();
