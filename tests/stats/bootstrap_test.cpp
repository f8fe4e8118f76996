// Bootstrap intervals: Efron & Tibshirani's worked example (the variance of the spatial test
// scores), the fast paths against the generic bootstrap on the same resamples, the quantile and
// BCa conventions, degenerate samples, determinism (same seed, same bits) and argument errors.
#include "teleassist/stats/bootstrap.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <numeric>
#include <stdexcept>
#include <vector>

#include "synthetic.hpp"

namespace teleassist::stats {
namespace {

double Mean(std::span<const double> x) {
  double s = 0.0;
  for (const double v : x) s += v;
  return s / static_cast<double>(x.size());
}
double Median(std::span<const double> x) {
  std::vector<double> s(x.begin(), x.end());
  std::sort(s.begin(), s.end());
  const std::size_t n = s.size();
  return n % 2 ? s[n / 2] : 0.5 * (s[n / 2 - 1] + s[n / 2]);
}
double PlugInVariance(std::span<const double> x) {
  const double m = Mean(x);
  double s = 0.0;
  for (const double v : x) s += (v - m) * (v - m);
  return s / static_cast<double>(x.size());
}
bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// E&T Table 14.1: spatial test scores A of 26 neurologically impaired children
const std::vector<double> kSpatialA = {48, 36, 20, 29, 42, 42, 20, 42, 22, 41, 45, 14, 6,
                                       0,  33, 28, 34, 4,  32, 24, 47, 41, 24, 26, 30, 41};

TEST(Bootstrap, EfronTibshiraniSpatialVariance) {
  // E&T §14.3: θ̂ = plug-in variance = 171.5, jackknife â = 0.061 (both free of Monte Carlo)
  std::vector<double> loo;
  for (std::size_t i = 0; i < kSpatialA.size(); ++i) {
    std::vector<double> rest = kSpatialA;
    rest.erase(rest.begin() + static_cast<long>(i));
    loo.push_back(PlugInVariance(rest));
  }
  EXPECT_NEAR(PlugInVariance(kSpatialA), 171.5, 0.05);  // the book's one decimal
  EXPECT_NEAR(JackknifeAcceleration(loo), 0.061, 0.0005);
  // E&T Table 14.2, 90 % intervals from B = 2000: BCa (115.8, 259.6), percentile (100.8, 233.9).
  // Ours use B = 20000 (Monte Carlo sd below 1.5); the book's endpoints carry the Monte Carlo
  // error of B = 2000, whose sd we estimated by repeating B = 2000 runs 150-200 times: BCa 2.2
  // (lower) and 4.4 (upper, further in the tail, and ẑ0 varies too), percentile 1.7 and 2.2.
  // Tolerance: 3 of those sd.
  constexpr double kBcaLo = 3 * 2.2, kBcaHi = 3 * 4.4, kPctLo = 3 * 1.7, kPctHi = 3 * 2.2;
  BootstrapOptions o;
  o.resamples = 20000;
  o.confidence = 0.90;
  const Estimate bca = Bootstrap(kSpatialA, PlugInVariance, IntervalMethod::kBca, o);
  const Estimate pct = Bootstrap(kSpatialA, PlugInVariance, IntervalMethod::kPercentile, o);
  EXPECT_NEAR(bca.value, 171.534, 0.001);
  EXPECT_NEAR(bca.ci.lo, 115.8, kBcaLo);
  EXPECT_NEAR(bca.ci.hi, 259.6, kBcaHi);
  EXPECT_NEAR(pct.ci.lo, 100.8, kPctLo);
  EXPECT_NEAR(pct.ci.hi, 233.9, kPctHi);
  // the variance's skew (â > 0, ẑ0 > 0) moves BCa up against the percentile interval, by more
  // than 3 Monte Carlo sd of the difference at B = 20000 (< 2): 15 and 26 in the book
  constexpr double kSeparation = 10.0;
  EXPECT_GT(bca.ci.lo - pct.ci.lo, kSeparation);
  EXPECT_GT(bca.ci.hi - pct.ci.hi, kSeparation);
  std::printf("spatial variance, 90 %%: BCa [%.1f, %.1f], percentile [%.1f, %.1f]\n", bca.ci.lo,
              bca.ci.hi, pct.ci.lo, pct.ci.hi);
}

TEST(Bootstrap, SummarizeComputesTheGenericStatisticsOnTheSameResamples) {
  Rng data(7);
  for (const int n : {2, 3, 10, 25, 50}) {
    const std::vector<double> x = testing::ExponentialSample(data, n);
    BootstrapOptions o;
    o.seed = SeedFor(kDefaultSeed, "summarize " + std::to_string(n));
    const SampleSummary s = Summarize(x, o);
    const Estimate mean = Bootstrap(x, Mean, IntervalMethod::kBca, o);
    const Estimate median = Bootstrap(x, Median, IntervalMethod::kPercentile, o);
    EXPECT_EQ(s.n, n);
    // the median is a selection: the same bits; the mean sums in another order (Σ c_i x_i)
    EXPECT_TRUE(SameBits(s.median.value, median.value)) << n;
    EXPECT_TRUE(SameBits(s.median.ci.lo, median.ci.lo)) << n;
    EXPECT_TRUE(SameBits(s.median.ci.hi, median.ci.hi)) << n;
    constexpr double kSumOrder = 1e-12;  // relative: 50 terms in another order
    EXPECT_NEAR(s.mean.value, mean.value, kSumOrder * mean.value) << n;
    EXPECT_NEAR(s.mean.ci.lo, mean.ci.lo, kSumOrder * mean.value) << n;
    EXPECT_NEAR(s.mean.ci.hi, mean.ci.hi, kSumOrder * mean.value) << n;
    EXPECT_LE(s.mean.ci.lo, s.mean.value);
    EXPECT_GE(s.mean.ci.hi, s.mean.value);
  }
}

TEST(Bootstrap, QuantileAndBcaConventions) {
  const std::vector<double> s = {1, 2, 3, 4};
  EXPECT_EQ(SortedQuantile(s, 0.0), 1.0);
  EXPECT_EQ(SortedQuantile(s, 0.5), 2.5);
  EXPECT_EQ(SortedQuantile(s, 1.0), 4.0);
  EXPECT_DOUBLE_EQ(SortedQuantile(s, 1.0 / 3.0), 2.0);
  // replicates symmetric about the estimate and â = 0: ẑ0 = 0, so BCa is the percentile interval
  std::vector<double> r(999);
  std::iota(r.begin(), r.end(), 1.0);
  std::vector<double> copy = r;
  const Interval bca = BcaInterval(&r, 500.0, 0.0, 0.95);
  const Interval pct = PercentileInterval(&copy, 0.95);
  EXPECT_NEAR(bca.lo, pct.lo, 1e-9);
  EXPECT_NEAR(bca.hi, pct.hi, 1e-9);
  EXPECT_NEAR(pct.lo, 1.0 + 998 * 0.025, 1e-9);
  // a positive acceleration moves both ends up; an estimate above the replicates' centre too
  std::vector<double> r2 = copy, r3 = copy;
  const Interval accelerated = BcaInterval(&r2, 500.0, 0.1, 0.95);
  const Interval biased = BcaInterval(&r3, 550.0, 0.0, 0.95);
  EXPECT_GT(accelerated.lo, pct.lo);
  EXPECT_GT(accelerated.hi, pct.hi);
  EXPECT_GT(biased.lo, pct.lo);
  EXPECT_GT(biased.hi, pct.hi);
}

TEST(Bootstrap, DegenerateSamples) {
  const BootstrapOptions o;
  const SampleSummary none = Summarize(std::vector<double>{}, o);
  EXPECT_EQ(none.n, 0);
  EXPECT_TRUE(std::isnan(none.mean.value) && !none.mean.ci.defined());
  const SampleSummary one = Summarize(std::vector<double>{4.5}, o);
  EXPECT_EQ(one.mean.value, 4.5);
  EXPECT_EQ(one.median.value, 4.5);
  EXPECT_EQ(one.std, 0.0);
  EXPECT_FALSE(one.mean.ci.defined());
  EXPECT_FALSE(one.median.ci.defined());
  const SampleSummary same = Summarize(std::vector<double>{2.0, 2.0, 2.0}, o);
  EXPECT_EQ(same.mean.ci.lo, 2.0);
  EXPECT_EQ(same.mean.ci.hi, 2.0);
  EXPECT_EQ(same.median.ci.lo, 2.0);
  const Estimate equal =
      PairedRatioOfMeans(std::vector<double>{3, 5, 8}, std::vector<double>{3, 5, 8}, o);
  EXPECT_EQ(equal.value, 1.0);
  EXPECT_EQ(equal.ci.lo, 1.0);
  EXPECT_EQ(equal.ci.hi, 1.0);
}

TEST(Bootstrap, PairedRatioScalesWithTheNumerator) {
  Rng data(3);
  std::vector<double> a, b, a3;
  for (int i = 0; i < 30; ++i) {
    b.push_back(10.0 + 5.0 * testing::Exponential(data));
    a.push_back(b.back() * (0.5 + 0.5 * testing::Uniform(data)));
    a3.push_back(3.0 * a.back());
  }
  const BootstrapOptions o;
  const Estimate r = PairedRatioOfMeans(a, b, o), r3 = PairedRatioOfMeans(a3, b, o);
  EXPECT_NEAR(r3.value, 3.0 * r.value, 1e-14);
  EXPECT_NEAR(r3.ci.lo, 3.0 * r.ci.lo, 1e-13);  // the same resamples, scaled
  EXPECT_NEAR(r3.ci.hi, 3.0 * r.ci.hi, 1e-13);
  EXPECT_LT(r.ci.lo, r.value);
  EXPECT_GT(r.ci.hi, r.value);
  // a ratio of a pair's own times is 1 whatever the pairs: resampling pairs keeps them together
  const Estimate self = PairedRatioOfMeans(b, b, o);
  EXPECT_EQ(self.ci.lo, 1.0);
  EXPECT_EQ(self.ci.hi, 1.0);
}

TEST(Bootstrap, SameSeedSameBitsOtherSeedOtherInterval) {
  Rng data(11);
  const std::vector<double> x = testing::ExponentialSample(data, 40);
  std::vector<double> y = testing::ExponentialSample(data, 40);
  for (double& v : y) v += 0.5;
  BootstrapOptions o;
  const SampleSummary a = Summarize(x, o), b = Summarize(x, o);
  for (const auto& [u, v] : {std::pair{a.mean.ci.lo, b.mean.ci.lo},
                             {a.mean.ci.hi, b.mean.ci.hi},
                             {a.median.ci.lo, b.median.ci.lo},
                             {a.median.ci.hi, b.median.ci.hi}})
    EXPECT_TRUE(SameBits(u, v));
  const Estimate r1 = PairedRatioOfMeans(x, y, o), r2 = PairedRatioOfMeans(x, y, o);
  EXPECT_TRUE(SameBits(r1.ci.lo, r2.ci.lo) && SameBits(r1.ci.hi, r2.ci.hi));
  o.seed = kDefaultSeed + 1;
  const SampleSummary c = Summarize(x, o);
  EXPECT_NE(c.mean.ci.lo, a.mean.ci.lo);
  EXPECT_EQ(c.mean.value, a.mean.value);  // the estimate itself does not resample
}

TEST(Bootstrap, GoldenStreamOfTheDefaultSeed) {
  // pins the resampling stream (mt19937_64, Lemire's bound, counts in draw order) and the
  // percentile convention, which use no libm: a change here changes every report's intervals
  Rng rng(kDefaultSeed);
  std::vector<std::uint64_t> first;
  for (int i = 0; i < 5; ++i) first.push_back(rng.Below(250));
  EXPECT_EQ(first, (std::vector<std::uint64_t>{242, 165, 190, 141, 75}));
  std::vector<double> x(25);
  std::iota(x.begin(), x.end(), 1.0);
  const SampleSummary s = Summarize(x, BootstrapOptions{});
  EXPECT_EQ(s.median.value, 13.0);
  EXPECT_EQ(s.median.ci.lo, 8.0);
  EXPECT_EQ(s.median.ci.hi, 18.0);
}

TEST(Bootstrap, RejectsBadOptionsAndData) {
  BootstrapOptions o;
  o.resamples = 1;
  EXPECT_THROW(Summarize(std::vector<double>{1, 2}, o), std::invalid_argument);
  o = {};
  o.confidence = 1.0;
  EXPECT_THROW(Summarize(std::vector<double>{1, 2}, o), std::invalid_argument);
  o = {};
  try {
    Summarize(std::vector<double>{1, NAN}, o);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("Summarize(): x[1] = nan"), std::string::npos);
  }
  EXPECT_THROW(PairedRatioOfMeans(std::vector<double>{1}, std::vector<double>{1, 2}, o),
               std::invalid_argument);
  try {
    PairedRatioOfMeans(std::vector<double>{1, 2}, std::vector<double>{1, -1}, o);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(
        std::string(e.what()).find("pair 1 is (2.000000, -1.000000), expected a >= 0 and b >= 0"),
        std::string::npos)
        << e.what();
  }
  try {
    PairedRatioOfMeans(std::vector<double>{1, 2}, std::vector<double>{0, 0}, o);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("every b is 0"), std::string::npos) << e.what();
  }
}

// Table I pairs a demonstration with itself, whose direct-control error is exactly 0: such pairs
// count in the ratio, a resample of only them is drawn again, and the intervals of data without
// zeros are unchanged (the same stream).
TEST(Bootstrap, PairedRatioWithZeroReferences) {
  const BootstrapOptions o;
  // two pairs, one with b = 0: of the resamples (counts 2/0, 1/1, 0/2) the first has Σb = 0 and
  // is drawn again, so every replicate is 4/2 = 2 or 6/4 = 1.5, and the interval spans them
  const Estimate r = PairedRatioOfMeans(std::vector<double>{1, 3}, std::vector<double>{0, 2}, o);
  EXPECT_EQ(r.value, 2.0);
  EXPECT_EQ(r.ci.lo, 1.5);
  EXPECT_EQ(r.ci.hi, 2.0);
  // a zero among many: the ratio is the ratio of sums, the interval around it
  Rng data(5);
  std::vector<double> a, b;
  for (int i = 0; i < 20; ++i) {
    b.push_back(i == 3 ? 0.0 : 1.0 + testing::Exponential(data));
    a.push_back(0.5 * b.back() + 0.1 * testing::Uniform(data));
  }
  const Estimate z = PairedRatioOfMeans(a, b, o);
  double sa = 0.0, sb = 0.0;
  for (int i = 0; i < 20; ++i) sa += a[i], sb += b[i];
  EXPECT_DOUBLE_EQ(z.value, sa / sb);
  EXPECT_LT(z.ci.lo, z.value);
  EXPECT_GT(z.ci.hi, z.value);
}

}  // namespace
}  // namespace teleassist::stats
