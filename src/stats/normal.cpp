// The standard normal CDF and quantile (normal.hpp).
#include "teleassist/stats/normal.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace teleassist::stats {
namespace {

constexpr double kSqrt2 = 1.4142135623730950488;
constexpr double kSqrt2Pi = 2.5066282746310005024;

// Abramowitz & Stegun 26.2.23: the upper-tail quantile for q in (0, 0.5], |error| < 4.5e-4
double UpperTailStart(double q) {
  const double t = std::sqrt(-2.0 * std::log(q));
  return t - (2.515517 + 0.802853 * t + 0.010328 * t * t) /
                 (1.0 + 1.432788 * t + 0.189269 * t * t + 0.001308 * t * t * t);
}

}  // namespace

double NormalCdf(double x) { return 0.5 * std::erfc(-x / kSqrt2); }

double NormalQuantile(double p) {
  if (!(p >= 0.0 && p <= 1.0)) {
    throw std::invalid_argument("NormalQuantile(): p = " + std::to_string(p) +
                                ", expected a probability in [0, 1]");
  }
  if (p == 0.0) return -std::numeric_limits<double>::infinity();
  if (p == 1.0) return std::numeric_limits<double>::infinity();
  if (p == 0.5) return 0.0;  // exactly, so a symmetric bootstrap gives ẑ0 = 0
  // work in the lower tail (q <= 0.5), where Φ(x) is computed without cancellation
  const bool upper = p > 0.5;
  const double q = upper ? 1.0 - p : p;
  double x = -UpperTailStart(q);
  // Halley steps on f(x) = Φ(x) − q: f' = φ(x), f'' = −x φ(x)
  for (int k = 0; k < 4; ++k) {
    const double e = NormalCdf(x) - q;
    const double u = e * kSqrt2Pi * std::exp(0.5 * x * x);
    const double step = u / (1.0 + 0.5 * x * u);
    x -= step;
    if (std::abs(step) <= 1e-15 * std::abs(x)) break;
  }
  return upper ? -x : x;
}

}  // namespace teleassist::stats
