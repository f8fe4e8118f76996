// Bootstrap intervals: percentile and BCa, the generic statistic and the fast paths for the mean,
// the median and the paired ratio of means (bootstrap.hpp).
#include "teleassist/stats/bootstrap.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <string>

#include "teleassist/stats/normal.hpp"

namespace teleassist::stats {
namespace {

void CheckOptions(const BootstrapOptions& o, const char* where) {
  if (o.resamples < 2) {
    throw std::invalid_argument(std::string(where) +
                                ": resamples = " + std::to_string(o.resamples) + ", expected >= 2");
  }
  if (!(o.confidence > 0.0 && o.confidence < 1.0)) {
    throw std::invalid_argument(std::string(where) + ": confidence = " +
                                std::to_string(o.confidence) + ", expected a level in (0, 1)");
  }
}

void CheckFinite(std::span<const double> x, const char* where, const char* name) {
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i])) {
      throw std::invalid_argument(std::string(where) + ": " + name + "[" + std::to_string(i) +
                                  "] = " + std::to_string(x[i]) + ", expected a finite value");
    }
  }
}

bool AllFinite(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

double Sum(std::span<const double> x) {
  double s = 0.0;
  for (const double v : x) s += v;
  return s;
}

// the median of sorted values: the middle one, or the mean of the two middle ones
double MedianOfSorted(std::span<const double> s) {
  const std::size_t n = s.size();
  return n % 2 == 1 ? s[n / 2] : 0.5 * (s[n / 2 - 1] + s[n / 2]);
}

// the median of a resample given as counts over the items, walking them in sorted order once:
// the value at 1-based rank (n + 1)/2 for odd n, the mean of ranks n/2 and n/2 + 1 for even n
double MedianOfCounts(const std::vector<int>& counts, std::span<const double> x,
                      const std::vector<std::size_t>& order) {
  const int n = static_cast<int>(x.size());
  const int k1 = (n + 1) / 2, k2 = n / 2 + 1;  // equal for odd n
  int cum = 0;
  double first = 0.0;  // the value at rank k1
  for (const std::size_t i : order) {
    if (counts[i] == 0) continue;
    const int before = cum;
    cum += counts[i];
    if (before < k1 && cum >= k1) first = x[i];
    if (cum >= k2) return k1 == k2 ? x[i] : 0.5 * (first + x[i]);
  }
  return first;  // not reached: the counts sum to n
}

}  // namespace

double SortedQuantile(std::span<const double> sorted, double q) {
  if (sorted.empty()) return NAN;
  const double h = static_cast<double>(sorted.size() - 1) * std::clamp(q, 0.0, 1.0);
  const std::size_t i = static_cast<std::size_t>(std::floor(h));
  if (i + 1 >= sorted.size()) return sorted.back();
  return sorted[i] + (h - static_cast<double>(i)) * (sorted[i + 1] - sorted[i]);
}

Interval PercentileInterval(std::vector<double>* replicates, double confidence) {
  if (replicates->empty() || !AllFinite(*replicates)) return {};
  std::sort(replicates->begin(), replicates->end());
  const double alpha = 0.5 * (1.0 - confidence);
  return {SortedQuantile(*replicates, alpha), SortedQuantile(*replicates, 1.0 - alpha)};
}

Interval BcaInterval(std::vector<double>* replicates, double estimate, double acceleration,
                     double confidence) {
  if (replicates->empty() || !AllFinite(*replicates) || !std::isfinite(estimate)) return {};
  std::vector<double>& r = *replicates;
  std::sort(r.begin(), r.end());
  if (r.front() == r.back()) return {r.front(), r.back()};
  // E&T Eq. 14.14: the bias correction from the replicates below the estimate (ties count half)
  const double B = static_cast<double>(r.size());
  const auto below = std::lower_bound(r.begin(), r.end(), estimate);
  const auto above = std::upper_bound(below, r.end(), estimate);
  const double proportion =
      (static_cast<double>(below - r.begin()) + 0.5 * static_cast<double>(above - below)) / B;
  const double z0 = NormalQuantile(std::clamp(proportion, 0.5 / B, 1.0 - 0.5 / B));
  // E&T Eq. 14.10: the adjusted levels
  const auto level = [&](double z) {
    const double w = z0 + z;
    const double denominator = 1.0 - acceleration * w;
    if (denominator <= 0.0) return w > 0.0 ? 1.0 : 0.0;
    return NormalCdf(z0 + w / denominator);
  };
  const double alpha = 0.5 * (1.0 - confidence);
  return {SortedQuantile(r, level(NormalQuantile(alpha))),
          SortedQuantile(r, level(NormalQuantile(1.0 - alpha)))};
}

double JackknifeAcceleration(std::span<const double> leave_one_out) {
  if (leave_one_out.empty()) return 0.0;
  const double mean = Sum(leave_one_out) / static_cast<double>(leave_one_out.size());
  double num = 0.0, den = 0.0;
  for (const double t : leave_one_out) {
    const double d = mean - t;
    num += d * d * d;
    den += d * d;
  }
  // E&T Eq. 14.15
  return den > 0.0 ? num / (6.0 * std::pow(den, 1.5)) : 0.0;
}

Estimate Bootstrap(std::span<const double> x, const Statistic& f, IntervalMethod method,
                   const BootstrapOptions& options) {
  CheckOptions(options, "Bootstrap()");
  CheckFinite(x, "Bootstrap()", "x");
  Estimate e;
  const int n = static_cast<int>(x.size());
  if (n == 0) return e;
  e.value = f(x);
  if (n < 2) return e;
  // B resamples, each passed in index order (item i repeated counts[i] times)
  Rng rng(options.seed);
  std::vector<int> counts;
  std::vector<double> resample(static_cast<std::size_t>(n));
  std::vector<double> replicates(static_cast<std::size_t>(options.resamples));
  for (double& t : replicates) {
    DrawCounts(rng, n, &counts);
    std::size_t k = 0;
    for (int i = 0; i < n; ++i) {
      for (int c = 0; c < counts[static_cast<std::size_t>(i)]; ++c)
        resample[k++] = x[static_cast<std::size_t>(i)];
    }
    t = f(resample);
  }
  if (method == IntervalMethod::kPercentile) {
    e.ci = PercentileInterval(&replicates, options.confidence);
    return e;
  }
  // the jackknife: f on each leave-one-out sample
  std::vector<double> loo(static_cast<std::size_t>(n)), rest(static_cast<std::size_t>(n - 1));
  for (int i = 0; i < n; ++i) {
    std::size_t k = 0;
    for (int j = 0; j < n; ++j) {
      if (j != i) rest[k++] = x[static_cast<std::size_t>(j)];
    }
    loo[static_cast<std::size_t>(i)] = f(rest);
  }
  e.ci = BcaInterval(&replicates, e.value, JackknifeAcceleration(loo), options.confidence);
  return e;
}

SampleSummary Summarize(std::span<const double> x, const BootstrapOptions& options) {
  CheckOptions(options, "Summarize()");
  CheckFinite(x, "Summarize()", "x");
  SampleSummary s;
  s.n = static_cast<int>(x.size());
  if (s.n == 0) return s;
  const std::size_t n = x.size();
  const double total = Sum(x);
  s.mean.value = total / static_cast<double>(n);
  double ss = 0.0;
  for (const double v : x) ss += (v - s.mean.value) * (v - s.mean.value);
  s.std = n > 1 ? std::sqrt(ss / static_cast<double>(n - 1)) : 0.0;
  std::vector<double> sorted(x.begin(), x.end());
  std::sort(sorted.begin(), sorted.end());
  s.median.value = MedianOfSorted(sorted);
  if (n < 2) return s;
  // the items in sorted order (ties by index), to read ranks off the counts
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return x[a] < x[b]; });
  Rng rng(options.seed);
  std::vector<int> counts;
  std::vector<double> means(static_cast<std::size_t>(options.resamples)), medians(means.size());
  for (std::size_t b = 0; b < means.size(); ++b) {
    DrawCounts(rng, s.n, &counts);
    double sum = 0.0;
    for (std::size_t i = 0; i < n; ++i) sum += counts[i] * x[i];
    means[b] = sum / static_cast<double>(n);
    medians[b] = MedianOfCounts(counts, x, order);
  }
  // the mean's jackknife in closed form
  std::vector<double> loo(n);
  for (std::size_t i = 0; i < n; ++i) loo[i] = (total - x[i]) / static_cast<double>(n - 1);
  s.mean.ci = BcaInterval(&means, s.mean.value, JackknifeAcceleration(loo), options.confidence);
  s.median.ci = PercentileInterval(&medians, options.confidence);
  return s;
}

Estimate PairedRatioOfMeans(std::span<const double> a, std::span<const double> b,
                            const BootstrapOptions& options) {
  CheckOptions(options, "PairedRatioOfMeans()");
  if (a.size() != b.size()) {
    throw std::invalid_argument("PairedRatioOfMeans(): a has " + std::to_string(a.size()) +
                                " values, b " + std::to_string(b.size()) + ", expected equal");
  }
  CheckFinite(a, "PairedRatioOfMeans()", "a");
  CheckFinite(b, "PairedRatioOfMeans()", "b");
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i] < 0.0 || b[i] < 0.0) {
      throw std::invalid_argument("PairedRatioOfMeans(): pair " + std::to_string(i) + " is (" +
                                  std::to_string(a[i]) + ", " + std::to_string(b[i]) +
                                  "), expected a >= 0 and b >= 0");
    }
  }
  Estimate e;
  const std::size_t n = a.size();
  if (n == 0) return e;
  const double sa = Sum(a), sb = Sum(b);
  if (!(sb > 0.0)) {
    throw std::invalid_argument("PairedRatioOfMeans(): every b is 0, expected a positive sum");
  }
  e.value = sa / sb;
  if (n < 2) return e;
  Rng rng(options.seed);
  std::vector<int> counts;
  std::vector<double> replicates(static_cast<std::size_t>(options.resamples));
  for (double& t : replicates) {
    double ra = 0.0, rb = 0.0;
    while (!(rb > 0.0)) {  // only pairs of b = 0 drawn: no ratio, drawn again
      DrawCounts(rng, static_cast<int>(n), &counts);
      ra = rb = 0.0;
      for (std::size_t i = 0; i < n; ++i) {
        ra += counts[i] * a[i];
        rb += counts[i] * b[i];
      }
    }
    t = ra / rb;
  }
  std::vector<double> loo(n, 0.0);  // all equal (â = 0) when leaving a pair out leaves Σb = 0
  const bool jackknife = std::all_of(b.begin(), b.end(), [sb](double v) { return sb - v > 0.0; });
  for (std::size_t i = 0; jackknife && i < n; ++i) loo[i] = (sa - a[i]) / (sb - b[i]);
  e.ci = BcaInterval(&replicates, e.value, JackknifeAcceleration(loo), options.confidence);
  return e;
}

}  // namespace teleassist::stats
