// The seeded index stream: the engine is the standard's mt19937_64, indices are uniform and in
// range, per-label seeds differ, and resample counts sum to n.
#include "teleassist/stats/resample.hpp"

#include <gtest/gtest.h>

#include <numeric>
#include <set>
#include <vector>

namespace teleassist::stats {
namespace {

TEST(Rng, EngineIsTheStandardsMt19937_64) {
  // [rand.predef]: the 10000th output of a default-constructed mt19937_64 (seed 5489)
  Rng rng(5489);
  std::uint64_t x = 0;
  for (int i = 0; i < 10000; ++i) x = rng.Next();
  EXPECT_EQ(x, 9981545732273789042ull);
}

TEST(Rng, BelowIsInRangeAndUniform) {
  // chi-square over 7 bins of 70000 draws: 6 degrees of freedom, 99.9 % quantile 22.46
  constexpr double kChiSquare999 = 22.46;
  Rng rng(11);
  std::vector<int> bins(7, 0);
  for (int i = 0; i < 70000; ++i) {
    const std::uint64_t k = rng.Below(7);
    ASSERT_LT(k, 7u);
    ++bins[k];
  }
  double chi2 = 0.0;
  for (const int b : bins) chi2 += (b - 10000.0) * (b - 10000.0) / 10000.0;
  EXPECT_LT(chi2, kChiSquare999);
  EXPECT_EQ(Rng(3).Below(1), 0u);
  // a bound near 2^64 exercises the rejection branch and still stays in range
  Rng big(5);
  const std::uint64_t n = (1ull << 63) + 12345;
  for (int i = 0; i < 1000; ++i) EXPECT_LT(big.Below(n), n);
}

TEST(Rng, SameSeedSameStreamOtherSeedOtherStream) {
  Rng a(42), b(42), c(43);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const std::uint64_t x = a.Below(1000);
    EXPECT_EQ(x, b.Below(1000));
    differs = differs || x != c.Below(1000);
  }
  EXPECT_TRUE(differs);
}

TEST(SeedFor, LabelsAndBasesGiveDistinctSeeds) {
  std::set<std::uint64_t> seeds;
  for (const char* label : {"", "a", "b", "valve/sc/time", "valve/sc/time ", "target/sc/time"}) {
    for (const std::uint64_t base : {std::uint64_t{0}, std::uint64_t{1}, kDefaultSeed})
      seeds.insert(SeedFor(base, label));
  }
  EXPECT_EQ(seeds.size(), 18u);
  EXPECT_EQ(SeedFor(kDefaultSeed, "x"), SeedFor(kDefaultSeed, "x"));
}

TEST(DrawCounts, CountsSumToNAndVary) {
  Rng rng(1);
  std::vector<int> counts;
  std::set<std::vector<int>> seen;
  for (int b = 0; b < 50; ++b) {
    DrawCounts(rng, 9, &counts);
    ASSERT_EQ(counts.size(), 9u);
    EXPECT_EQ(std::accumulate(counts.begin(), counts.end(), 0), 9);
    seen.insert(counts);
  }
  EXPECT_GT(seen.size(), 45u);  // 9^9 resamples: repeats are rare
  DrawCounts(rng, 0, &counts);
  EXPECT_TRUE(counts.empty());
}

}  // namespace
}  // namespace teleassist::stats
