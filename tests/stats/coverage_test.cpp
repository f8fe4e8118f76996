// Coverage of the 95 % bootstrap intervals on synthetic data with known parameters: the mean
// (BCa) and the median (percentile) of normal and exponential samples, and the paired ratio of
// means (BCa) of skewed, correlated pairs.
//
// Tolerance. Each scenario draws R = 1000 seeded samples and counts the intervals C that contain
// the true value. For a method whose coverage is exactly 0.95, C ~ Binomial(1000, 0.95):
// mean 950, sd sqrt(1000 · 0.95 · 0.05) = 6.89. The test accepts |C − 950| <= 3.29 sd = 22
// (two-sided 0.1 % of the binomial: a correct method fails a given seed once in a thousand), i.e.
// coverage in [0.928, 0.972]. A 90 % interval passed as 95 % (coverage 0.90, C sd 9.5) lies 2.9 sd
// below that band (the test below checks that the band rejects it). n = 50 per sample keeps the
// bootstrap's own coverage error (O(1/n) for BCa, E&T ch. 22) inside the band: the seeded runs
// give 0.936 (paired ratio) to 0.954 (exponential median); the BCa ratio's shortfall of about
// 1.4 % is the method's, printed so a reader sees how near the band's edge it is.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "synthetic.hpp"
#include "teleassist/stats/bootstrap.hpp"

namespace teleassist::stats {
namespace {

constexpr int kRepetitions = 1000;
constexpr int kSampleSize = 50;
constexpr double kBand = 22.0 / kRepetitions;  // 3.29 binomial sd of the covered fraction

struct Coverage {
  int mean = 0, median = 0;
};

// the fraction of R summaries whose intervals contain the true mean and median
Coverage SummaryCoverage(const std::string& name, double confidence, double true_mean,
                         double true_median, const std::function<std::vector<double>(Rng&)>& draw) {
  Coverage c;
  for (int r = 0; r < kRepetitions; ++r) {
    Rng data(SeedFor(1, name + " data " + std::to_string(r)));
    BootstrapOptions o;
    o.confidence = confidence;
    o.seed = SeedFor(kDefaultSeed, name + " " + std::to_string(r));
    const SampleSummary s = Summarize(draw(data), o);
    c.mean += s.mean.ci.Contains(true_mean);
    c.median += s.median.ci.Contains(true_median);
  }
  return c;
}

double Fraction(int covered) { return static_cast<double>(covered) / kRepetitions; }

TEST(Coverage, NormalMeanAndMedian) {
  const Coverage c = SummaryCoverage("normal", 0.95, 10.0, 10.0, [](Rng& rng) {
    return testing::NormalSample(rng, kSampleSize, 10.0, 2.0);
  });
  EXPECT_NEAR(Fraction(c.mean), 0.95, kBand);
  EXPECT_NEAR(Fraction(c.median), 0.95, kBand);
  std::printf("coverage, normal n=%d: mean (BCa) %.3f, median (percentile) %.3f\n", kSampleSize,
              Fraction(c.mean), Fraction(c.median));
}

TEST(Coverage, ExponentialMeanAndMedian) {
  // rate 1: mean 1, median ln 2; right-skewed like completion times
  const Coverage c = SummaryCoverage("exponential", 0.95, 1.0, std::log(2.0), [](Rng& rng) {
    return testing::ExponentialSample(rng, kSampleSize);
  });
  EXPECT_NEAR(Fraction(c.mean), 0.95, kBand);
  EXPECT_NEAR(Fraction(c.median), 0.95, kBand);
  std::printf("coverage, exponential n=%d: mean (BCa) %.3f, median (percentile) %.3f\n",
              kSampleSize, Fraction(c.mean), Fraction(c.median));
}

TEST(Coverage, PairedRatioOfMeans) {
  // b = 10 + 5·Exp(1) (DC's skewed times), a = 0.7·b·u with u log-normal, E u = 1, independent
  // of b: E a / E b = 0.7 exactly; the pairs are strongly correlated
  constexpr double kRatio = 0.7, kSigma = 0.3;
  int covered = 0;
  for (int r = 0; r < kRepetitions; ++r) {
    Rng data(SeedFor(1, "ratio data " + std::to_string(r)));
    std::vector<double> a, b;
    for (int i = 0; i < kSampleSize; ++i) {
      b.push_back(10.0 + 5.0 * testing::Exponential(data));
      const double u = std::exp(kSigma * testing::Normal(data) - 0.5 * kSigma * kSigma);
      a.push_back(kRatio * b.back() * u);
    }
    BootstrapOptions o;
    o.seed = SeedFor(kDefaultSeed, "ratio " + std::to_string(r));
    covered += PairedRatioOfMeans(a, b, o).ci.Contains(kRatio);
  }
  EXPECT_NEAR(Fraction(covered), 0.95, kBand);
  std::printf("coverage, paired ratio n=%d: %.3f\n", kSampleSize, Fraction(covered));
}

TEST(Coverage, BandRejectsANinetyPercentInterval) {
  // the same procedure at a 90 % level: its coverage falls outside the 95 % band, so the band can
  // tell a mislabelled level from sampling error
  const Coverage c = SummaryCoverage("normal90", 0.90, 10.0, 10.0, [](Rng& rng) {
    return testing::NormalSample(rng, kSampleSize, 10.0, 2.0);
  });
  EXPECT_LT(Fraction(c.mean), 0.95 - kBand);
  EXPECT_NEAR(Fraction(c.mean), 0.90, kBand);
}

}  // namespace
}  // namespace teleassist::stats
