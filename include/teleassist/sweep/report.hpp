#pragma once
/// @file
/// `teleassist report <sweep-dir>`: every trial's metrics.json merged into summary.csv and
/// summary.md (one row per trial with its swept values; groups of equal swept values other than
/// `seed` and the random keys with n, success rate, mean ± sample std of completion time over the
/// successful trials, of end error and of the trajectory error), and PNG plots through gnuplot: for
/// every numeric swept key X other than seed, completion time, end error and success rate against
/// X, one line per combination of the other grouping keys (e.g. per `assistance.mode`), error bars
/// ± one std. Merging shards is a report over their shared folder.

#include <filesystem>
#include <string>
#include <vector>

namespace teleassist::sweep {

struct ReportOptions {
  bool allow_missing = false;  ///< report the complete trials even when others are missing
  bool plots = true;           ///< PNG plots (skipped with a note when gnuplot is absent)
};

struct ReportSummary {
  int trials = 0, complete = 0;
  std::vector<std::string> missing;  ///< IDs without a complete trial folder
  int groups = 0;
  std::vector<std::filesystem::path> plots;
  std::string note;  ///< why plots are missing, if they are
};

/// The metrics a report takes from metrics.json, in column order.
const std::vector<std::string>& ReportMetrics();

/// Writes summary.csv, summary.md and plots/*.png into `dir`.
/// @throws core::MissingInputError (66) naming the missing trial IDs when some are missing and
///         !allow_missing, or without sweep.json; core::FileFormatError for a malformed
///         metrics.json.
ReportSummary WriteReport(const std::filesystem::path& dir, const ReportOptions& options);

}  // namespace teleassist::sweep
