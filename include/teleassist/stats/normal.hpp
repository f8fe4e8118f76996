#pragma once
/// @file
/// The standard normal distribution: Φ and Φ⁻¹, for the bootstrap's BCa correction, the Wilson
/// interval's z and the Wilcoxon test's normal approximation.

namespace teleassist::stats {

/// Φ(x) = P(Z <= x), Z ~ N(0, 1), through std::erfc (accurate in both tails).
double NormalCdf(double x);

/// Φ⁻¹(p) for p in (0, 1): −inf at 0, +inf at 1. The start is Abramowitz & Stegun 26.2.23
/// (|error| < 4.5e-4), refined by Halley steps on std::erfc until the step is below 1e-15
/// relative (at most 4; cubic convergence), so the result is within a few ulp of the exact
/// quantile (tests: z_0.975 = 1.959963984540054, and Φ(Φ⁻¹(p)) = p over 1e-300 … 1 − 1e-16).
/// @throws std::invalid_argument for p outside [0, 1] or NaN.
double NormalQuantile(double p);

}  // namespace teleassist::stats
