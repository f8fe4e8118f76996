#pragma once
/// @file
/// `teleassist report <sweep-dir>`: every trial's metrics.json merged into
/// - summary.csv: one row per trial with its swept values and metrics, its cell and, in sweeps
///   that vary `assistance.mode`, its direct-control partner and time ratio;
/// - cells.csv: one row per cell (trials with equal swept values other than the replicate keys:
///   `seed`, the random keys and ReportOptions::replicate_keys) with n, the success rate and its
///   Wilson interval, the mean (BCa) and median (percentile) completion time of the successful
///   trials with 95 % bootstrap intervals, the end error, and for each mode other than `dc` its
///   paired comparison with `dc` over the trials that share every other swept value (seed
///   included): pairs by outcome, the ratio of mean times with its paired-bootstrap interval and
///   the Wilcoxon signed-rank p-value (module stats says which statistics and why);
/// - summary.md: the cell table, the paired table and the trial table;
/// - plots/*.png through gnuplot: for every numeric swept key X, completion time, end error and
///   success rate against X with their intervals as error bars, one line per combination of the
///   other grouping keys (e.g. per mode), and the time ratio to DC against X.
/// Resampling is seeded (`resampling_seed`, one stream per cell and statistic), so the same
/// trials give byte-identical files. Merging shards is a report over their shared folder.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "teleassist/stats/resample.hpp"

namespace teleassist::sweep {

struct ReportOptions {
  bool allow_missing = false;  ///< report the complete trials even when others are missing
  bool plots = true;           ///< PNG plots (skipped with a note when gnuplot is absent)
  std::uint64_t resampling_seed = stats::kDefaultSeed;  ///< `--resampling-seed`
  int resamples = 2000;                                 ///< bootstrap B
  /// Swept keys whose values are replicates of a cell rather than conditions (besides `seed`
  /// and the random keys), e.g. an operator index of a population.
  std::vector<std::string> replicate_keys;
};

struct ReportSummary {
  int trials = 0, complete = 0;
  std::vector<std::string> missing;  ///< IDs without a complete trial folder
  int groups = 0;                    ///< cells
  int comparisons = 0;               ///< cells paired with direct control
  std::vector<std::filesystem::path> plots;
  std::string note;  ///< why plots are missing, if they are
};

/// The metrics a report takes from metrics.json, in column order.
const std::vector<std::string>& ReportMetrics();

/// Writes summary.csv, cells.csv, summary.md and plots/*.png into `dir`.
/// @throws core::MissingInputError (66) naming the missing trial IDs when some are missing and
///         !allow_missing, or without sweep.json; core::FileFormatError for a malformed
///         metrics.json.
ReportSummary WriteReport(const std::filesystem::path& dir, const ReportOptions& options);

}  // namespace teleassist::sweep
