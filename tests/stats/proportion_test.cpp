// Wilson score intervals against the published values of Newcombe (1998) and the formula's
// properties (bounds at 0 and n, symmetry, nesting by level), and the argument errors.
#include "teleassist/stats/proportion.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace teleassist::stats {
namespace {

// Newcombe's table gives 4 decimals: agreement to half a unit in the last one
constexpr double kTableRounding = 5e-5;

TEST(Wilson, MatchesNewcombe1998TableII) {
  // R. G. Newcombe, Statistics in Medicine 17:857-872 (1998), Table II, method 3 (score method
  // without continuity correction), 95 % intervals for 81/263, 15/148, 0/20 and 1/29
  struct Case {
    int k, n;
    double lo, hi;
  };
  for (const Case c : {Case{81, 263, 0.2553, 0.3662}, Case{15, 148, 0.0624, 0.1605},
                       Case{0, 20, 0.0, 0.1611}, Case{1, 29, 0.0061, 0.1718}}) {
    const Proportion p = Wilson(c.k, c.n);
    EXPECT_NEAR(p.lo, c.lo, kTableRounding) << c.k << "/" << c.n;
    EXPECT_NEAR(p.hi, c.hi, kTableRounding) << c.k << "/" << c.n;
    EXPECT_DOUBLE_EQ(p.rate, static_cast<double>(c.k) / c.n);
  }
}

TEST(Wilson, BoundsAreExactAtZeroAndAll) {
  const Proportion none = Wilson(0, 10), all = Wilson(10, 10);
  EXPECT_EQ(none.lo, 0.0);
  EXPECT_GT(none.hi, 0.0);
  EXPECT_EQ(all.hi, 1.0);
  EXPECT_LT(all.lo, 1.0);
  // symmetric in successes and failures
  EXPECT_NEAR(none.hi, 1.0 - all.lo, 1e-15);
  const Proportion a = Wilson(3, 17), b = Wilson(14, 17);
  EXPECT_NEAR(a.lo, 1.0 - b.hi, 1e-15);
  EXPECT_NEAR(a.hi, 1.0 - b.lo, 1e-15);
}

TEST(Wilson, HigherLevelGivesWiderNestedInterval) {
  const Proportion p90 = Wilson(7, 20, 0.90), p95 = Wilson(7, 20), p99 = Wilson(7, 20, 0.99);
  EXPECT_LT(p95.lo, p90.lo);
  EXPECT_GT(p95.hi, p90.hi);
  EXPECT_LT(p99.lo, p95.lo);
  EXPECT_GT(p99.hi, p95.hi);
  EXPECT_TRUE(p90.lo < p90.rate && p90.rate < p90.hi);
}

TEST(Wilson, EmptySampleHasNoInterval) {
  const Proportion p = Wilson(0, 0);
  EXPECT_EQ(p.n, 0);
  EXPECT_TRUE(std::isnan(p.rate) && std::isnan(p.lo) && std::isnan(p.hi));
}

TEST(Wilson, RejectsImpossibleCountsAndLevels) {
  EXPECT_THROW(Wilson(5, 4), std::invalid_argument);
  EXPECT_THROW(Wilson(-1, 4), std::invalid_argument);
  EXPECT_THROW(Wilson(1, 4, 1.0), std::invalid_argument);
  try {
    Wilson(5, 4);
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "Wilson(): 5 successes of 4, expected 0 <= successes <= n");
  }
}

}  // namespace
}  // namespace teleassist::stats
