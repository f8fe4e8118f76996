#pragma once
/// @file
/// The Wilcoxon signed-rank test of paired differences d_i (F. Wilcoxon, "Individual comparisons
/// by ranking methods", Biometrics Bulletin 1, 1945): H0, each d_i is symmetric about 0 (e.g. the
/// two modes of a pair are exchangeable); two-sided p-value.
///
/// - **Zeros: Pratt's method** by default (J. W. Pratt, "Remarks on zeros and ties in the Wilcoxon
///   signed rank procedures", JASA 54, 1959): rank |d| over all pairs, zeros included, then drop
///   the zeros' ranks. Wilcoxon's own rule (drop the zeros, then rank) is kWilcoxon; Pratt showed
///   it can make a sample look less significant when a difference is moved toward the
///   alternative, a paradox his rule avoids. Zeros arise here when two trials end on the same
///   control tick.
/// - **Ties**: mid-ranks.
/// - T⁺ = the sum of the ranks of the positive differences, over the m non-zero ones.
/// - **Exact** for m <= `exact_max_n` (default 50): the permutation distribution of T⁺ given the
///   observed ranks (each sign ±1 with probability ½), by dynamic programming over the doubled
///   mid-ranks (integers), so it is exact with ties and zeros too (conditional on them);
///   p = min(1, 2·min(P(T⁺ <= t), P(T⁺ >= t))).
/// - **Normal approximation** for larger m: the same distribution's exact moments,
///   E T⁺ = Σ r_i / 2 and Var T⁺ = Σ r_i² / 4 over the non-zero differences' ranks r_i. Without
///   ties and zeros these are n(n+1)/4 and n(n+1)(2n+1)/24; they contain the tie correction
///   (−Σ(t³ − t)/48) and Pratt's zero correction. Continuity correction ½:
///   z = max(0, |T⁺ − E| − ½) / sd, p = 2(1 − Φ(z)).
/// - m = 0 (every difference zero, or none): p = 1.

#include <span>

namespace teleassist::stats {

enum class ZeroMethod { kPratt, kWilcoxon };

struct WilcoxonOptions {
  ZeroMethod zeros = ZeroMethod::kPratt;
  int exact_max_n = 50;               ///< exact distribution up to this many non-zero differences
  bool continuity_correction = true;  ///< for the normal approximation
};

struct WilcoxonResult {
  int n = 0;                           ///< non-zero differences (the m above)
  int zeros = 0;                       ///< zero differences
  double t_plus = 0.0, t_minus = 0.0;  ///< rank sums of the positive / negative differences
  double z = 0.0;                      ///< the normal approximation's statistic (0 when exact)
  double p_value = 1.0;                ///< two-sided
  bool exact = false;
};

/// @throws std::invalid_argument for non-finite differences or exact_max_n < 0.
WilcoxonResult WilcoxonSignedRank(std::span<const double> differences,
                                  const WilcoxonOptions& options = {});

}  // namespace teleassist::stats
