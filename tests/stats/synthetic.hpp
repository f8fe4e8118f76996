#pragma once
// Synthetic samples for the statistics tests, from the module's own seeded stream (Rng::Next), so
// they are the same on every standard library (std::normal_distribution is not).
#include <cmath>
#include <cstdint>
#include <vector>

#include "teleassist/stats/resample.hpp"

namespace teleassist::stats::testing {

/// Uniform in (0, 1): the top 53 bits, offset by half a step so it is never 0.
inline double Uniform(Rng& rng) {
  return (static_cast<double>(rng.Next() >> 11) + 0.5) * 0x1.0p-53;
}
/// N(0, 1) by Box–Muller (one of the pair).
inline double Normal(Rng& rng) {
  const double u = Uniform(rng), v = Uniform(rng);
  return std::sqrt(-2.0 * std::log(u)) * std::cos(6.283185307179586 * v);
}
/// Exponential with rate 1.
inline double Exponential(Rng& rng) { return -std::log(Uniform(rng)); }

inline std::vector<double> NormalSample(Rng& rng, int n, double mu, double sigma) {
  std::vector<double> x(static_cast<std::size_t>(n));
  for (double& v : x) v = mu + sigma * Normal(rng);
  return x;
}
inline std::vector<double> ExponentialSample(Rng& rng, int n) {
  std::vector<double> x(static_cast<std::size_t>(n));
  for (double& v : x) v = Exponential(rng);
  return x;
}

}  // namespace teleassist::stats::testing
