// Φ and Φ⁻¹: tabulated quantiles, the round trip through both tails, symmetry, errors.
#include "teleassist/stats/normal.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace teleassist::stats {
namespace {

// a few ulp of the value: the Halley refinement reaches machine precision
constexpr double kQuantileTolerance = 4e-15;

TEST(Normal, QuantilesMatchTabulatedValues) {
  // z values to 16 digits (e.g. NIST/SEMATECH e-Handbook 1.3.6.7.1; z_0.975 = 1.959963984540054)
  EXPECT_NEAR(NormalQuantile(0.975), 1.959963984540054, kQuantileTolerance * 2);
  EXPECT_NEAR(NormalQuantile(0.95), 1.6448536269514722, kQuantileTolerance * 2);
  EXPECT_NEAR(NormalQuantile(0.995), 2.5758293035489004, kQuantileTolerance * 3);
  EXPECT_NEAR(NormalQuantile(0.8413447460685429), 1.0, kQuantileTolerance);
  EXPECT_EQ(NormalQuantile(0.5), 0.0);
  EXPECT_EQ(NormalQuantile(0.0), -INFINITY);
  EXPECT_EQ(NormalQuantile(1.0), INFINITY);
}

TEST(Normal, QuantileInvertsCdfInBothTails) {
  for (const double p : {1e-300, 1e-100, 1e-20, 1e-8, 1e-3, 0.025, 0.2, 0.5, 0.7, 0.975, 0.999,
                         1.0 - 1e-10, 1.0 - 1e-16}) {
    const double x = NormalQuantile(p);
    // relative in the tail that holds p without cancellation
    if (p <= 0.5) {
      EXPECT_NEAR(NormalCdf(x) / p, 1.0, 1e-13) << p;
    } else {
      EXPECT_NEAR((1.0 - NormalCdf(x)) / (1.0 - p), 1.0, 1e-6) << p;  // 1 − p carries p's rounding
    }
  }
}

TEST(Normal, QuantileIsOddAboutOneHalf) {
  // dyadic p, so 1 − p is exact and the two calls see the same tail probability
  for (const double p : {0.25, 0.125, 0.0625, 0x1.0p-20}) {
    EXPECT_EQ(NormalQuantile(p), -NormalQuantile(1.0 - p)) << p;
  }
}

TEST(Normal, CdfValues) {
  EXPECT_DOUBLE_EQ(NormalCdf(0.0), 0.5);
  EXPECT_NEAR(NormalCdf(1.959963984540054), 0.975, 1e-16);
  EXPECT_NEAR(NormalCdf(-10.0), 7.619853024160527e-24, 1e-36);  // the lower tail keeps precision
}

TEST(Normal, QuantileRejectsNonProbabilities) {
  EXPECT_THROW(NormalQuantile(-0.1), std::invalid_argument);
  EXPECT_THROW(NormalQuantile(1.5), std::invalid_argument);
  EXPECT_THROW(NormalQuantile(NAN), std::invalid_argument);
  try {
    NormalQuantile(2.0);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("expected a probability in [0, 1]"), std::string::npos);
  }
}

}  // namespace
}  // namespace teleassist::stats
