// The Wilcoxon signed-rank test against Hollander & Wolfe's textbook example, against brute-force
// enumeration of the sign flips (with ties and zeros, both zero rules), the normal
// approximation's moments against that enumeration, and the argument errors.
#include "teleassist/stats/wilcoxon.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "teleassist/stats/normal.hpp"

namespace teleassist::stats {
namespace {

// An independent, slow oracle: mid-ranks by counting, then all 2^m sign patterns.
struct Enumerated {
  double t_plus = 0, mean = 0, var = 0, p = 1;
  int m = 0;
};
Enumerated Enumerate(const std::vector<double>& d, ZeroMethod zeros) {
  std::vector<double> ranked;  // the magnitudes that take ranks
  for (const double v : d) {
    if (v != 0.0 || zeros == ZeroMethod::kPratt) ranked.push_back(std::abs(v));
  }
  std::vector<double> ranks;  // of the non-zero differences, with their signs
  std::vector<int> signs;
  for (const double v : d) {
    if (v == 0.0) continue;
    double less = 0, equal = 0;
    for (const double r : ranked) {
      less += r < std::abs(v);
      equal += r == std::abs(v);
    }
    ranks.push_back(less + (equal + 1) / 2);  // mid-rank of the tie group
    signs.push_back(v > 0 ? 1 : -1);
  }
  Enumerated e;
  e.m = static_cast<int>(ranks.size());
  for (int i = 0; i < e.m; ++i) e.t_plus += signs[i] > 0 ? ranks[i] : 0.0;
  const long patterns = 1L << e.m;
  double le = 0, ge = 0, sum = 0, sum2 = 0;
  for (long s = 0; s < patterns; ++s) {
    double t = 0;
    for (int i = 0; i < e.m; ++i) t += (s >> i) & 1 ? ranks[i] : 0.0;
    le += t <= e.t_plus;
    ge += t >= e.t_plus;
    sum += t;
    sum2 += t * t;
  }
  e.mean = sum / patterns;
  e.var = sum2 / patterns - e.mean * e.mean;
  e.p = std::min(1.0, 2.0 * std::min(le, ge) / patterns);
  return e;
}

TEST(Wilcoxon, HollanderWolfeHamiltonDepressionExample) {
  // M. Hollander & D. A. Wolfe, Nonparametric Statistical Methods (Wiley 1973), pp. 29-30: the
  // Hamilton depression scale factor IV of 9 patients at the first (x) and second (y) visit after
  // a tranquilizer. T+ = 40; exact one-sided P(T+ >= 40) = 10/512 = 0.0195, so two-sided
  // 20/512 = 0.0390625 (the example in R's ?wilcox.test).
  const std::vector<double> x = {1.83, 0.50, 1.62, 2.48, 1.68, 1.88, 1.55, 3.06, 1.30};
  const std::vector<double> y = {0.878, 0.647, 0.598, 2.05, 1.06, 1.29, 1.06, 3.14, 1.29};
  std::vector<double> d;
  for (std::size_t i = 0; i < x.size(); ++i) d.push_back(x[i] - y[i]);
  const WilcoxonResult w = WilcoxonSignedRank(d);
  EXPECT_TRUE(w.exact);
  EXPECT_EQ(w.n, 9);
  EXPECT_EQ(w.zeros, 0);
  EXPECT_EQ(w.t_plus, 40.0);
  EXPECT_EQ(w.t_minus, 5.0);
  EXPECT_EQ(w.p_value, 20.0 / 512.0);  // dyadic: exact in binary
  // the differences the other way round: the same p, the rank sums swapped
  std::vector<double> minus;
  for (const double v : d) minus.push_back(-v);
  const WilcoxonResult m = WilcoxonSignedRank(minus);
  EXPECT_EQ(m.t_plus, 5.0);
  EXPECT_EQ(m.p_value, w.p_value);
}

TEST(Wilcoxon, ExactMatchesEnumerationWithTiesAndZeros) {
  const std::vector<double> d = {0.0, 0.0, 1.5,  -1.5, 2.0, 2.0, -3.0, 4.0,
                                 4.0, 4.0, -0.5, 5.0,  6.5, 0.0, 7.0,  2.0};
  for (const ZeroMethod zeros : {ZeroMethod::kPratt, ZeroMethod::kWilcoxon}) {
    const Enumerated e = Enumerate(d, zeros);
    WilcoxonOptions o;
    o.zeros = zeros;
    const WilcoxonResult w = WilcoxonSignedRank(d, o);
    EXPECT_TRUE(w.exact);
    EXPECT_EQ(w.n, e.m);
    EXPECT_EQ(w.zeros, 3);
    EXPECT_EQ(w.t_plus, e.t_plus);
    EXPECT_NEAR(w.p_value, e.p, 1e-15) << (zeros == ZeroMethod::kPratt ? "Pratt" : "Wilcoxon");
  }
}

TEST(Wilcoxon, PrattRanksZerosWilcoxonDropsThem) {
  // |d| = 0, 2, 3, 1: Pratt ranks 1..4 and drops rank 1; Wilcoxon ranks 2, 3, 1
  const std::vector<double> d = {0.0, 2.0, 3.0, -1.0};
  WilcoxonOptions wilcoxon;
  wilcoxon.zeros = ZeroMethod::kWilcoxon;
  const WilcoxonResult p = WilcoxonSignedRank(d), w = WilcoxonSignedRank(d, wilcoxon);
  EXPECT_EQ(p.t_plus, 7.0);
  EXPECT_EQ(p.t_minus, 2.0);
  EXPECT_EQ(w.t_plus, 5.0);
  EXPECT_EQ(w.t_minus, 1.0);
  EXPECT_EQ(p.n, 3);
  EXPECT_EQ(w.n, 3);
}

TEST(Wilcoxon, NormalApproximationUsesTheConditionalMoments) {
  // forced to the normal approximation, with ties and zeros: its mean and variance are those of
  // the enumerated sign-flip distribution (the tie and zero corrections)
  const std::vector<double> d = {0.0, 0.0, 1.5,  -1.5, 2.0, 2.0, -3.0, 4.0,
                                 4.0, 4.0, -0.5, 5.0,  6.5, 0.0, 7.0,  2.0};
  for (const ZeroMethod zeros : {ZeroMethod::kPratt, ZeroMethod::kWilcoxon}) {
    const Enumerated e = Enumerate(d, zeros);
    WilcoxonOptions o;
    o.zeros = zeros;
    o.exact_max_n = 0;
    const WilcoxonResult w = WilcoxonSignedRank(d, o);
    EXPECT_FALSE(w.exact);
    const double z = std::max(0.0, std::abs(e.t_plus - e.mean) - 0.5) / std::sqrt(e.var);
    EXPECT_NEAR(std::abs(w.z), z, 1e-12);
    EXPECT_NEAR(w.p_value, 2.0 * (1.0 - NormalCdf(z)), 1e-12);
    o.continuity_correction = false;
    EXPECT_NEAR(std::abs(WilcoxonSignedRank(d, o).z),
                std::abs(e.t_plus - e.mean) / std::sqrt(e.var), 1e-12);
  }
}

TEST(Wilcoxon, NormalApproximationIsCloseToExactForFortyPairs) {
  // |d| = 1..40, negative for every third: T+ = 547, p about 0.07; the continuity-corrected
  // normal p within 0.005 of the exact one
  std::vector<double> d;
  for (int i = 1; i <= 40; ++i) d.push_back(i % 3 ? i : -i);
  WilcoxonOptions normal;
  normal.exact_max_n = 0;
  const WilcoxonResult exact = WilcoxonSignedRank(d), approx = WilcoxonSignedRank(d, normal);
  ASSERT_TRUE(exact.exact);
  ASSERT_FALSE(approx.exact);
  EXPECT_EQ(exact.t_plus, 547.0);
  EXPECT_GT(exact.p_value, 0.03);
  EXPECT_LT(exact.p_value, 0.15);
  EXPECT_NEAR(approx.p_value, exact.p_value, 0.005);
  // no ties: the textbook moments n(n+1)/4 = 410 and n(n+1)(2n+1)/24 = 5535
  EXPECT_NEAR(std::abs(approx.z), (std::abs(approx.t_plus - 410.0) - 0.5) / std::sqrt(5535.0),
              1e-12);
}

TEST(Wilcoxon, NoEvidenceWithoutNonZeroDifferences) {
  const WilcoxonResult none = WilcoxonSignedRank(std::vector<double>{});
  EXPECT_EQ(none.n, 0);
  EXPECT_EQ(none.p_value, 1.0);
  const WilcoxonResult zeros = WilcoxonSignedRank(std::vector<double>{0.0, 0.0});
  EXPECT_EQ(zeros.n, 0);
  EXPECT_EQ(zeros.zeros, 2);
  EXPECT_EQ(zeros.p_value, 1.0);
  // a single pair can never be significant: p = 1
  EXPECT_EQ(WilcoxonSignedRank(std::vector<double>{3.0}).p_value, 1.0);
}

TEST(Wilcoxon, RejectsNonFiniteDifferences) {
  try {
    WilcoxonSignedRank(std::vector<double>{1.0, NAN});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("difference 1 is nan"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace teleassist::stats
