// Wilson score intervals (proportion.hpp).
#include "teleassist/stats/proportion.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "teleassist/stats/normal.hpp"

namespace teleassist::stats {

Proportion Wilson(int successes, int n, double confidence) {
  if (n < 0 || successes < 0 || successes > n) {
    throw std::invalid_argument("Wilson(): " + std::to_string(successes) + " successes of " +
                                std::to_string(n) + ", expected 0 <= successes <= n");
  }
  if (!(confidence > 0.0 && confidence < 1.0)) {
    throw std::invalid_argument("Wilson(): confidence = " + std::to_string(confidence) +
                                ", expected a level in (0, 1)");
  }
  Proportion p;
  p.successes = successes;
  p.n = n;
  if (n == 0) {
    p.rate = p.lo = p.hi = NAN;
    return p;
  }
  const double k = successes, m = n;
  const double z = NormalQuantile(1.0 - 0.5 * (1.0 - confidence)), z2 = z * z;
  const double center = (k + 0.5 * z2) / (m + z2);
  const double half = z / (m + z2) * std::sqrt(k * (m - k) / m + 0.25 * z2);
  p.rate = k / m;
  // at k = 0 and k = n the bound is 0 (1) analytically; round-off would leave ~1e-17
  p.lo = successes == 0 ? 0.0 : std::max(0.0, center - half);
  p.hi = successes == n ? 1.0 : std::min(1.0, center + half);
  return p;
}

}  // namespace teleassist::stats
