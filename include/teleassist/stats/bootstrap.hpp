#pragma once
/// @file
/// Nonparametric bootstrap confidence intervals (B. Efron & R. J. Tibshirani, "An Introduction to
/// the Bootstrap", Chapman & Hall 1993; "E&T" below), deterministic under a seed (resample.hpp).
///
/// Which interval for which statistic:
/// - **Mean: BCa** (bias-corrected and accelerated, E&T ch. 14, Eq. 14.9–14.15). Completion times
///   are right-skewed (a long tail of slow trials), where the percentile interval is only
///   first-order accurate and undercovers; BCa's endpoints are second-order accurate and it is
///   transformation-respecting (E&T §14.3; ch. 22). Its acceleration â comes from the jackknife
///   (Eq. 14.15), which is reliable for smooth statistics such as the mean and a ratio of means.
/// - **Median: percentile** (E&T §13.3). The median is not smooth: the jackknife, and with it
///   BCa's â, is inconsistent for it (E&T §11.6), and its bootstrap distribution sits on a few
///   order statistics, which makes BCa's ẑ0 coarse too. The percentile interval needs neither.
/// - **Paired ratio of means: BCa** over resampled pairs (E&T §10.3 bootstrap a ratio of means
///   the same way, over subjects; see PairedRatioOfMeans).
///
/// Conventions (all documented so a reader can recompute an interval):
/// - B = `resamples` (default 2000, as E&T use for BCa in ch. 14); each resample draws n indices
///   with replacement (DrawCounts) from Rng(seed).
/// - Quantiles of the B sorted replicates θ*_(1) <= … <= θ*_(B): linear interpolation at
///   h = (B − 1)·q between θ*_(⌊h⌋+1) and θ*_(⌊h⌋+2) (Hyndman & Fan's type 7).
/// - Percentile interval: the quantiles at α and 1 − α, α = (1 − confidence)/2.
/// - BCa: ẑ0 = Φ⁻¹((#{θ* < θ̂} + ½·#{θ* = θ̂}) / B), the proportion clamped to [½/B, 1 − ½/B] so
///   ẑ0 stays finite; â = Σ(θ̄ − θ_(i))³ / (6·(Σ(θ̄ − θ_(i))²)^{3/2}) over the n leave-one-out
///   values θ_(i) (0 when they are all equal); the quantiles at
///   α₁,₂ = Φ(ẑ0 + (ẑ0 + z)/(1 − â(ẑ0 + z))), z = Φ⁻¹(α) and Φ⁻¹(1 − α) (a non-positive
///   denominator sends the level to 0 or 1: the extreme replicate).
/// - n = 0: value NaN, no interval; n = 1: the value, no interval (one observation has no
///   spread to resample). Every replicate equal: the interval [θ̂, θ̂].
/// - The data must be finite; a statistic must not depend on the order of its input (resamples
///   are passed in index order, item i repeated counts[i] times).

#include <cmath>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "teleassist/stats/resample.hpp"

namespace teleassist::stats {

/// Below this many observations reports mark bootstrap intervals (†): the resamples of so few
/// values take few distinct values (3 means for n = 2, 10 for n = 3), and the intervals' coverage
/// falls well below nominal, so read them as the spread of the data, not as 95 % intervals.
inline constexpr int kFewObservations = 10;

/// A two-sided interval; NaN endpoints when undefined.
struct Interval {
  double lo = NAN, hi = NAN;
  bool defined() const { return !std::isnan(lo) && !std::isnan(hi); }
  bool Contains(double x) const { return defined() && lo <= x && x <= hi; }
};

/// A point estimate with its confidence interval.
struct Estimate {
  double value = NAN;
  Interval ci;
};

enum class IntervalMethod { kPercentile, kBca };

struct BootstrapOptions {
  int resamples = 2000;               ///< B, >= 2
  double confidence = 0.95;           ///< two-sided level, in (0, 1)
  std::uint64_t seed = kDefaultSeed;  ///< of this estimate's stream (SeedFor derives one per label)
};

/// A statistic of one sample (order-independent).
using Statistic = std::function<double(std::span<const double>)>;

/// θ̂ = f(x) with a bootstrap interval by `method` (BCa: jackknife over the n leave-one-out
/// samples, so n + B evaluations of f).
/// @throws std::invalid_argument for bad options or non-finite data.
Estimate Bootstrap(std::span<const double> x, const Statistic& f, IntervalMethod method,
                   const BootstrapOptions& options);

/// What a report says about one sample (e.g. a cell's completion times).
struct SampleSummary {
  int n = 0;
  Estimate mean;     ///< BCa interval
  Estimate median;   ///< percentile interval (the mean of the two middle values for even n)
  double std = NAN;  ///< sample standard deviation (n − 1); 0 for n = 1
};

/// Mean and median with their intervals from one set of B resamples (the same resamples as
/// Bootstrap() draws with this seed; the fast path computes both statistics from the counts).
/// @throws std::invalid_argument for bad options or non-finite data.
SampleSummary Summarize(std::span<const double> x, const BootstrapOptions& options);

/// Σa / Σb over n pairs (a_i, b_i), with a BCa interval from resampling whole pairs (the pairs'
/// correlation kept) and the jackknife over pairs. a and b must be non-negative (times, squared
/// errors) with Σb > 0. A b of 0 is allowed (Table I: a demonstration against itself has no
/// error): a resample whose Σb is 0 (only such pairs drawn) has no ratio and is drawn again, and
/// when leaving a pair out leaves Σb = 0 the acceleration is 0 (the bias-corrected percentile
/// interval). With every b > 0 no resample is redrawn.
/// @throws std::invalid_argument for unequal lengths, bad options, or such data.
Estimate PairedRatioOfMeans(std::span<const double> a, std::span<const double> b,
                            const BootstrapOptions& options);

/// The interval parts, for callers with their own replicates. `replicates` is sorted in place.
Interval PercentileInterval(std::vector<double>* replicates, double confidence);
Interval BcaInterval(std::vector<double>* replicates, double estimate, double acceleration,
                     double confidence);
/// â from leave-one-out values (E&T Eq. 14.15).
double JackknifeAcceleration(std::span<const double> leave_one_out);
/// Type-7 quantile of sorted values, q in [0, 1].
double SortedQuantile(std::span<const double> sorted, double q);

}  // namespace teleassist::stats
