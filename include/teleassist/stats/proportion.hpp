#pragma once
/// @file
/// Success rates with Wilson score intervals (E. B. Wilson, "Probable inference, the law of
/// succession, and statistical inference", JASA 22, 1927): the interval of p that a score test at
/// the level does not reject, p̂ = k/n,
///   (k + z²/2) / (n + z²)  ±  z / (n + z²) · sqrt(k(n − k)/n + z²/4),   z = Φ⁻¹(1 − α/2).
/// Unlike the Wald interval p̂ ± z·sqrt(p̂(1 − p̂)/n) it stays inside [0, 1], is not empty at
/// k = 0 or k = n, and its coverage stays near nominal for small n (R. G. Newcombe, "Two-sided
/// confidence intervals for the single proportion: comparison of seven methods", Statistics in
/// Medicine 17, 1998, method 3, recommended there; L. D. Brown, T. T. Cai & A. DasGupta,
/// "Interval estimation for a binomial proportion", Statistical Science 16, 2001, recommend it
/// for n <= 40). No continuity correction.

namespace teleassist::stats {

struct Proportion {
  int successes = 0, n = 0;
  double rate = 0.0;          ///< k/n; NaN for n = 0
  double lo = 0.0, hi = 0.0;  ///< the interval; NaN for n = 0; exactly 0 (k = 0) and 1 (k = n)
};

/// @throws std::invalid_argument unless 0 <= successes <= n and confidence is in (0, 1).
Proportion Wilson(int successes, int n, double confidence = 0.95);

}  // namespace teleassist::stats
