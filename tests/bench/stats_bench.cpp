// The statistics a report computes for 10^4 trials: 40 cells (4 modes × 10 conditions) of 250
// trials each. Per cell the Wilson interval of the success rate and the mean (BCa) and median
// (percentile) of the successful trials' times with B = 2000; per non-DC cell the paired
// comparison with the DC cell of the same condition (ratio of means, paired BCa, Wilcoxon).
// Baseline in the same run: std::sort of the same 10^4 times (BM_SortBaseline), and
// BM_StatisticsOverSortRatio times both alternately and reports the ratio.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "teleassist/stats/bootstrap.hpp"
#include "teleassist/stats/paired.hpp"
#include "teleassist/stats/proportion.hpp"

namespace teleassist::stats {
namespace {

constexpr int kModes = 4, kConditions = 10, kTrials = 250;

struct Trial {
  bool success;
  double time_s;
};

// cell (mode m, condition c): trial k is operator/seed k; DC is mode 0
std::vector<std::vector<Trial>> MakeTrials() {
  Rng rng(1);
  std::vector<std::vector<Trial>> cells(kModes * kConditions);
  for (int c = 0; c < kConditions; ++c) {
    std::vector<double> person(kTrials);  // the operator's own speed, shared by its modes
    for (double& p : person) p = 10.0 + 8.0 * static_cast<double>(rng.Below(1000)) / 1000.0;
    for (int m = 0; m < kModes; ++m) {
      for (int k = 0; k < kTrials; ++k) {
        const double noise = -std::log((static_cast<double>(rng.Below(1u << 30)) + 0.5) /
                                       static_cast<double>(1u << 30));
        cells[m * kConditions + c].push_back(
            {rng.Below(10) != 0, person[k] * (1.0 - 0.1 * m) + 2.0 * noise});
      }
    }
  }
  return cells;
}

double AllStatistics(const std::vector<std::vector<Trial>>& cells) {
  double sink = 0.0;
  std::vector<double> times;
  std::vector<PairedTrial> pairs;
  for (int m = 0; m < kModes; ++m) {
    for (int c = 0; c < kConditions; ++c) {
      const std::vector<Trial>& cell = cells[m * kConditions + c];
      const std::string label = std::to_string(m) + "/" + std::to_string(c);
      int ok = 0;
      times.clear();
      for (const Trial& t : cell) {
        ok += t.success;
        if (t.success) times.push_back(t.time_s);
      }
      const Proportion p = Wilson(ok, kTrials);
      BootstrapOptions o;
      o.seed = SeedFor(kDefaultSeed, label + "/time");
      const SampleSummary s = Summarize(times, o);
      sink += p.lo + s.mean.ci.lo + s.median.ci.hi;
      if (m == 0) continue;
      const std::vector<Trial>& dc = cells[c];
      pairs.clear();
      for (int k = 0; k < kTrials; ++k)
        pairs.push_back({cell[k].success, cell[k].time_s, dc[k].success, dc[k].time_s});
      o.seed = SeedFor(kDefaultSeed, label + "/ratio");
      const PairedComparison cmp = ComparePaired(pairs, o);
      sink += cmp.ratio.ci.hi + cmp.wilcoxon.p_value;
    }
  }
  return sink;
}

double SortAll(const std::vector<std::vector<Trial>>& cells) {
  std::vector<double> all;
  all.reserve(kModes * kConditions * kTrials);
  for (const std::vector<Trial>& cell : cells) {
    for (const Trial& t : cell) all.push_back(t.time_s);
  }
  std::sort(all.begin(), all.end());
  return all[all.size() / 2];
}

void BM_StatisticsOf10kTrials(benchmark::State& state) {
  const auto cells = MakeTrials();
  for (auto _ : state) benchmark::DoNotOptimize(AllStatistics(cells));
  state.SetItemsProcessed(state.iterations() * kModes * kConditions * kTrials);
}

void BM_SortBaseline(benchmark::State& state) {
  const auto cells = MakeTrials();
  for (auto _ : state) benchmark::DoNotOptimize(SortAll(cells));
  state.SetItemsProcessed(state.iterations() * kModes * kConditions * kTrials);
}

// both, alternately, in one run: the ratio is what PERFORMANCE.md records
void BM_StatisticsOverSortRatio(benchmark::State& state) {
  const auto cells = MakeTrials();
  double stats_s = 0.0, sort_s = 0.0;
  constexpr int kSorts = 100;  // a sort takes ~1 ms: time a block of them
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(AllStatistics(cells));
    const auto t1 = std::chrono::steady_clock::now();
    for (int i = 0; i < kSorts; ++i) benchmark::DoNotOptimize(SortAll(cells));
    const auto t2 = std::chrono::steady_clock::now();
    stats_s += std::chrono::duration<double>(t1 - t0).count();
    sort_s += std::chrono::duration<double>(t2 - t1).count() / kSorts;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["statistics_s"] = stats_s / n;
  state.counters["sort_s"] = sort_s / n;
  state.counters["statistics_over_sort"] = stats_s / sort_s;
}

// the parts: one cell's summary and one paired comparison (250 trials)
void BM_SummarizeCell(benchmark::State& state) {
  const auto cells = MakeTrials();
  std::vector<double> times;
  for (const Trial& t : cells[0]) times.push_back(t.time_s);
  for (auto _ : state) benchmark::DoNotOptimize(Summarize(times, BootstrapOptions{}));
}

void BM_ComparePairedCell(benchmark::State& state) {
  const auto cells = MakeTrials();
  std::vector<PairedTrial> pairs;
  for (int k = 0; k < kTrials; ++k) {
    pairs.push_back({cells[kConditions][k].success, cells[kConditions][k].time_s,
                     cells[0][k].success, cells[0][k].time_s});
  }
  for (auto _ : state) benchmark::DoNotOptimize(ComparePaired(pairs, BootstrapOptions{}));
}

BENCHMARK(BM_StatisticsOf10kTrials)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SortBaseline)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_StatisticsOverSortRatio)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SummarizeCell)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ComparePairedCell)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace teleassist::stats

BENCHMARK_MAIN();
