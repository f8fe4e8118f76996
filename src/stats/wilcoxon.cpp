// The Wilcoxon signed-rank test: Pratt's or Wilcoxon's zeros, mid-ranks, the exact conditional
// distribution by dynamic programming, the normal approximation (wilcoxon.hpp).
#include "teleassist/stats/wilcoxon.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "teleassist/stats/normal.hpp"

namespace teleassist::stats {
namespace {

struct Ranked {
  double magnitude;
  int sign;  // −1, 0, +1
};

// the doubled mid-ranks (integers) and signs of the non-zero differences
void DoubledRanks(std::span<const double> d, ZeroMethod zeros, std::vector<long>* ranks2,
                  std::vector<int>* signs, int* zero_count) {
  std::vector<Ranked> items;
  *zero_count = 0;
  for (const double v : d) {
    if (v == 0.0) ++*zero_count;
    if (v != 0.0 || zeros == ZeroMethod::kPratt) items.push_back({std::abs(v), (v > 0) - (v < 0)});
  }
  std::sort(items.begin(), items.end(),
            [](const Ranked& a, const Ranked& b) { return a.magnitude < b.magnitude; });
  // a tie group at 0-based positions [i, j) shares the mid-rank (i + 1 + j)/2
  for (std::size_t i = 0; i < items.size();) {
    std::size_t j = i + 1;
    while (j < items.size() && items[j].magnitude == items[i].magnitude) ++j;
    for (std::size_t k = i; k < j; ++k) {
      if (items[k].sign == 0) continue;  // Pratt: a zero keeps its rank out of the sums
      ranks2->push_back(static_cast<long>(i + 1 + j));
      signs->push_back(items[k].sign);
    }
    i = j;
  }
}

// P(T⁺ <= t) and P(T⁺ >= t) under random signs, over doubled ranks (so t2 = 2 t)
void ExactTails(const std::vector<long>& ranks2, long t2, double* p_le, double* p_ge) {
  long total = 0;
  for (const long r : ranks2) total += r;
  std::vector<double> dist(static_cast<std::size_t>(total + 1), 0.0);
  dist[0] = 1.0;
  long reach = 0;
  for (const long r : ranks2) {
    // each rank joins the sum with probability ½ (dyadic values: exact for up to 53 ranks)
    for (long s = reach + r; s >= 0; --s) {
      const double with = s >= r ? dist[static_cast<std::size_t>(s - r)] : 0.0;
      dist[static_cast<std::size_t>(s)] = 0.5 * (dist[static_cast<std::size_t>(s)] + with);
    }
    reach += r;
  }
  *p_le = *p_ge = 0.0;
  for (long s = 0; s <= total; ++s) {
    if (s <= t2) *p_le += dist[static_cast<std::size_t>(s)];
    if (s >= t2) *p_ge += dist[static_cast<std::size_t>(s)];
  }
}

}  // namespace

WilcoxonResult WilcoxonSignedRank(std::span<const double> differences,
                                  const WilcoxonOptions& options) {
  for (std::size_t i = 0; i < differences.size(); ++i) {
    if (!std::isfinite(differences[i])) {
      throw std::invalid_argument("WilcoxonSignedRank(): difference " + std::to_string(i) + " is " +
                                  std::to_string(differences[i]) + ", expected a finite value");
    }
  }
  if (options.exact_max_n < 0) {
    throw std::invalid_argument("WilcoxonSignedRank(): exact_max_n = " +
                                std::to_string(options.exact_max_n) + ", expected >= 0");
  }
  WilcoxonResult w;
  std::vector<long> ranks2;
  std::vector<int> signs;
  DoubledRanks(differences, options.zeros, &ranks2, &signs, &w.zeros);
  w.n = static_cast<int>(ranks2.size());
  long plus2 = 0, minus2 = 0;
  double sum_r2_squared = 0.0;
  for (std::size_t i = 0; i < ranks2.size(); ++i) {
    (signs[i] > 0 ? plus2 : minus2) += ranks2[i];
    sum_r2_squared += static_cast<double>(ranks2[i]) * static_cast<double>(ranks2[i]);
  }
  w.t_plus = 0.5 * static_cast<double>(plus2);
  w.t_minus = 0.5 * static_cast<double>(minus2);
  if (w.n == 0) return w;
  if (w.n <= options.exact_max_n) {
    double p_le = 0.0, p_ge = 0.0;
    ExactTails(ranks2, plus2, &p_le, &p_ge);
    w.exact = true;
    w.p_value = std::min(1.0, 2.0 * std::min(p_le, p_ge));
    return w;
  }
  // the conditional distribution's moments: E = Σr/2, Var = Σr²/4 (r = r2/2)
  const double mean = 0.25 * static_cast<double>(plus2 + minus2);
  const double sd = std::sqrt(sum_r2_squared / 16.0);
  const double deviation = w.t_plus - mean;
  const double cc = options.continuity_correction ? 0.5 : 0.0;
  const double z = std::max(0.0, std::abs(deviation) - cc) / sd;
  w.z = deviation < 0 ? -z : z;
  w.p_value = std::min(1.0, std::erfc(z / std::sqrt(2.0)));
  return w;
}

}  // namespace teleassist::stats
