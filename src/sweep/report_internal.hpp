#pragma once
// Internal to module sweep: what `teleassist report` keeps per trial and per cell, shared by
// report.cpp (reading, statistics, tables) and report_plots.cpp (gnuplot). Not installed.

#include <cstddef>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "teleassist/stats/paired.hpp"
#include "teleassist/stats/proportion.hpp"
#include "teleassist/sweep/report.hpp"
#include "teleassist/sweep/sweep.hpp"

namespace teleassist::sweep::report_detail {

/// One complete trial.
struct Row {
  const ManifestEntry* entry = nullptr;
  std::map<std::string, double> metrics;  ///< NaN when absent
  int cell = -1;                          ///< index into the cells
  const Row* dc = nullptr;                ///< its direct-control partner (mode sweeps)
};

/// Trials with equal values of the grouping keys (every swept key but the replicate keys).
struct Cell {
  std::vector<std::string> values;  ///< of the grouping keys, in their order
  std::vector<const Row*> rows;
  stats::Proportion success;
  stats::SampleSummary completion, end_error, rmse;  ///< completion: successful trials only
  bool compared = false;                             ///< a mode other than dc with its DC pairs
  stats::PairedComparison vs_dc;                     ///< this mode (A) against dc (B)
};

/// Which swept keys group, which are aliases, which one is the mode.
struct Layout {
  std::vector<std::size_t> group_keys;         ///< indices into Manifest::keys
  std::map<std::size_t, std::string> aliases;  ///< " = other.key" for keys swept together
  int mode = -1;  ///< position of `assistance.mode` among group_keys, −1 without
};

inline constexpr const char* kModeKey = "assistance.mode";

/// Numbers for tables: fixed digits, "–" for NaN.
std::string Num(double v, int digits);
/// "v [lo, hi]" (scaled), "v" without an interval, "–" without a value; a bootstrap interval of
/// fewer than stats::kFewObservations observations `n` is marked " †" (n < 0: not a bootstrap).
std::string WithInterval(const stats::Estimate& e, double scale, int digits, int n = -1);
bool IsNumber(const std::string& text, double* value);

/// For every numeric grouping key X: completion time, end error and success rate against X with
/// their 95 % intervals as error bars, one line per combination of the other grouping keys, and
/// in mode sweeps the paired time ratio to DC. Returns the Markdown image lines; plots and notes
/// go into `summary`.
std::vector<std::string> WritePlots(const std::filesystem::path& dir, const Manifest& manifest,
                                    const Layout& layout, const std::vector<Cell>& cells,
                                    double confidence, ReportSummary* summary);

}  // namespace teleassist::sweep::report_detail
