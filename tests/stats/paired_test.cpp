// Paired comparisons: failures counted per side and kept out of the ratio and the test, the ratio
// and the test on the complete pairs, and the errors.
#include "teleassist/stats/paired.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

namespace teleassist::stats {
namespace {

TEST(ComparePaired, CountsFailuresAndUsesOnlyCompletePairs) {
  std::vector<PairedTrial> pairs = {
      {true, 8.0, true, 10.0},  {true, 6.0, true, 9.0},   {true, 12.0, true, 11.0},
      {true, 7.0, true, 10.0},  {false, 0.0, true, 10.0}, {true, 5.0, false, 0.0},
      {false, 0.0, false, 0.0}, {true, 9.0, true, 12.0},
  };
  const PairedComparison c = ComparePaired(pairs, BootstrapOptions{});
  EXPECT_EQ(c.pairs, 8);
  EXPECT_EQ(c.both_succeeded, 5);
  EXPECT_EQ(c.only_a_failed, 1);
  EXPECT_EQ(c.only_b_failed, 1);
  EXPECT_EQ(c.both_failed, 1);
  // (8 + 6 + 12 + 7 + 9) / (10 + 9 + 11 + 10 + 12) = 42 / 52
  EXPECT_DOUBLE_EQ(c.ratio.value, 42.0 / 52.0);
  EXPECT_TRUE(c.ratio.ci.defined());
  EXPECT_LT(c.ratio.ci.lo, c.ratio.value);
  EXPECT_GT(c.ratio.ci.hi, c.ratio.value);
  // differences −2, −3, +1, −3, −3: ranks 2, 4, 1, 4, 4 → T+ = 1, exact two-sided p = 2·2/32
  EXPECT_EQ(c.wilcoxon.n, 5);
  EXPECT_EQ(c.wilcoxon.t_plus, 1.0);
  EXPECT_TRUE(c.wilcoxon.exact);
  EXPECT_DOUBLE_EQ(c.wilcoxon.p_value, 4.0 / 32.0);
}

TEST(ComparePaired, NoCompletePairNoRatio) {
  const std::vector<PairedTrial> pairs = {{false, 0.0, true, 10.0}, {true, 4.0, false, 0.0}};
  const PairedComparison c = ComparePaired(pairs, BootstrapOptions{});
  EXPECT_EQ(c.both_succeeded, 0);
  EXPECT_TRUE(std::isnan(c.ratio.value));
  EXPECT_FALSE(c.ratio.ci.defined());
  EXPECT_EQ(c.wilcoxon.p_value, 1.0);
}

TEST(ComparePaired, RejectsASuccessWithoutATime) {
  const std::vector<PairedTrial> pairs = {{true, 4.0, true, 10.0}, {true, -1.0, true, 3.0}};
  try {
    ComparePaired(pairs, BootstrapOptions{});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("pair 1 succeeded with times (-1.000000, 3.000000)"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace teleassist::stats
