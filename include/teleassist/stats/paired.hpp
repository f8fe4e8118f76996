#pragma once
/// @file
/// Comparing a mode A with a reference B (direct control) over the same operators and initial
/// conditions: pairs of trials that differ only in the mode.
///
/// **The ratio** is the ratio of means over the pairs in which both trials succeeded,
/// R = Σ t_A / Σ t_B, with a BCa interval from resampling whole pairs (PairedRatioOfMeans).
/// Why this ratio: it is the quantity the paper's Table II prints (mean mode time over mean DC
/// time, e.g. valve SC 13.6 / 18.2 = 0.75), so the interval brackets the number shown beside
/// it; it is a smooth statistic, where BCa and the jackknife apply; and it weighs a pair by its
/// time, as the total time of the sessions. The mean of per-pair ratios is biased
/// (E[a/b] ≠ E[a]/E[b]) and not symmetric in A and B; the geometric mean of ratios is symmetric
/// but is not the paper's number.
///
/// **Failures** are handled explicitly: a failed trial has no completion time (the time limit
/// is not a measurement, and a trial that gives up ends early), so imputing one would invent
/// data. The ratio and the Wilcoxon test use the pairs in which both succeeded; the pairs in
/// which only A, only B, or both failed are counted beside them, and a report prints those counts
/// (and each side's success rate with its Wilson interval) next to the ratio, since conditioning
/// on joint success favours a mode that fails its hard cases.
///
/// **The test** is the Wilcoxon signed-rank test (wilcoxon.hpp) of d_i = t_A − t_B over the same
/// pairs as the ratio.

#include <span>

#include "teleassist/stats/bootstrap.hpp"
#include "teleassist/stats/wilcoxon.hpp"

namespace teleassist::stats {

/// One pair: the two trials' outcomes (time ignored for a failed trial).
struct PairedTrial {
  bool a_success = false;
  double a_time = 0.0;
  bool b_success = false;
  double b_time = 0.0;
};

struct PairedComparison {
  int pairs = 0;           ///< all pairs
  int both_succeeded = 0;  ///< the pairs the ratio and the test use
  int only_a_failed = 0, only_b_failed = 0, both_failed = 0;
  Estimate ratio;           ///< Σ t_A / Σ t_B, paired BCa (NaN without a complete pair)
  WilcoxonResult wilcoxon;  ///< on t_A − t_B
};

/// @throws std::invalid_argument for bad options, or a successful trial's time that is not finite
///         and positive.
PairedComparison ComparePaired(std::span<const PairedTrial> pairs,
                               const BootstrapOptions& bootstrap,
                               const WilcoxonOptions& wilcoxon = {});

}  // namespace teleassist::stats
