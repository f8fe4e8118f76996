// Paired comparison of a mode with direct control: failure counts, ratio of means with a paired
// BCa interval, Wilcoxon signed-rank test (paired.hpp).
#include "teleassist/stats/paired.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace teleassist::stats {

PairedComparison ComparePaired(std::span<const PairedTrial> pairs,
                               const BootstrapOptions& bootstrap, const WilcoxonOptions& wilcoxon) {
  PairedComparison c;
  c.pairs = static_cast<int>(pairs.size());
  std::vector<double> a, b, d;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const PairedTrial& p = pairs[i];
    if (!p.a_success || !p.b_success) {
      ++(!p.a_success && !p.b_success ? c.both_failed
         : !p.a_success               ? c.only_a_failed
                                      : c.only_b_failed);
      continue;
    }
    if (!(std::isfinite(p.a_time) && p.a_time > 0.0 && std::isfinite(p.b_time) && p.b_time > 0.0)) {
      throw std::invalid_argument("ComparePaired(): pair " + std::to_string(i) +
                                  " succeeded with "
                                  "times (" +
                                  std::to_string(p.a_time) + ", " + std::to_string(p.b_time) +
                                  "), expected finite and positive");
    }
    a.push_back(p.a_time);
    b.push_back(p.b_time);
    d.push_back(p.a_time - p.b_time);
  }
  c.both_succeeded = static_cast<int>(a.size());
  c.ratio = PairedRatioOfMeans(a, b, bootstrap);
  c.wilcoxon = WilcoxonSignedRank(d, wilcoxon);
  return c;
}

}  // namespace teleassist::stats
