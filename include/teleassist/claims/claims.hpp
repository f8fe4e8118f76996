#pragma once
/// @file
/// Claims that can fail: every result docs/RESULTS.md states, as a check on the tables that
/// `teleassist reproduce` writes (table1.csv, table2.csv) and on the cells of sweep reports
/// (cells.csv of `teleassist report`), judged on the statistic's 95 % interval, not on its point
/// value. `teleassist reproduce --check` runs the plan, the sweeps the claims name, and the check;
/// a failed claim makes it exit with core::ExitCode::kClaimFailed (3).
///
/// A claims file (configs/claims.yaml beside the plan; docs/FORMATS.md, "Claims"):
///
///   sweeps:                       # sweeps some claims are about, run into <out>/sweeps/
///     - {name: valve_delay_mode, file: sweeps/valve_delay_mode.yaml}
///   claims:
///     - id: table1.valve.sc_below_dc
///       says: Table I, valve, simulation: SC's error is below DC's
///       doc: "RESULTS.md: Table I"
///       table: table1              # table1, table2 or sweep:<name>
///       where: {protocol: simulation, task: valve, model: testbed, mode: sc, set: test}
///       statistic: ratio_to_dc
///       below: 1                   # its interval's upper end below 1
///       plans: [quick, full]       # the default
///
/// The bounds, on the interval [lo, hi] of the selected row's statistic:
/// `below: b` hi < b; `above: b` lo > b; `not_below: b` hi >= b (not shown below b);
/// `not_above: b` lo <= b; `contains: b` lo <= b <= hi; `below_row: {where}` hi < the other
/// row's lo (the same table and statistic); `above_row: {where}` lo > the other row's hi.
/// A statistic without an interval (too few observations, no pairs) fails every bound.

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace teleassist::claims {

enum class Bound { kBelow, kAbove, kNotBelow, kNotAbove, kContains, kBelowRow, kAboveRow };

/// One row of a table: `where` are (column, value) pairs; a value matches a field that is equal
/// as text or, when both read as numbers, equal as numbers.
struct RowSelection {
  std::vector<std::pair<std::string, std::string>> where;
  std::string place;  ///< line:column of the `where` in the claims file, for messages
  std::string key;    ///< its key path, e.g. `claims[3].where`
};

struct Claim {
  std::string id, says, doc;
  std::string table;  ///< `table1`, `table2` or `sweep:<name>`
  RowSelection row;
  std::string statistic;
  Bound bound = Bound::kBelow;
  double value = 0.0;  ///< the bound's number (not for the row bounds)
  RowSelection other;  ///< the row bounds' other row
  std::vector<std::string> plans = {"quick", "full"};
};

/// A sweep claims are about: `file` (relative to the claims file); `replicate_keys` are passed to
/// its report (sweep::ReportOptions), e.g. a population's member index.
struct ClaimSweep {
  std::string name;
  std::filesystem::path file;
  std::vector<std::string> replicate_keys;
};

struct ClaimsFile {
  std::filesystem::path file;
  std::vector<ClaimSweep> sweeps;
  std::vector<Claim> claims;
};

/// The statistics a claim can name, per table kind (`table1`, `table2`, `sweep`): the value's
/// column and its interval's columns ("" for a value computed from two columns: success_rate is
/// successes / trials in table1 and table2).
struct StatisticColumns {
  std::string name, value, lo, hi;
};
const std::vector<StatisticColumns>& Statistics(const std::string& table_kind);

/// Reads and checks a claims file: known keys, one bound per claim, a known table and statistic,
/// unique ids, every `sweep:<name>` listed under `sweeps`.
/// @throws core::MissingInputError (66) for a missing file; core::ConfigError (65) naming the
///         file, line:column and key.
ClaimsFile LoadClaims(const std::filesystem::path& file);

/// The sweeps the claims of `plan` (`quick`, `full`) are about.
std::vector<const ClaimSweep*> SweepsFor(const ClaimsFile& claims, const std::string& plan);

/// Where a sweep's outputs go under a results folder: `<results>/sweeps/<name>`.
std::filesystem::path SweepDir(const std::filesystem::path& results, const std::string& name);

struct SweepRunOptions {
  std::filesystem::path program;     ///< the `teleassist` executable
  std::filesystem::path source_dir;  ///< the project (defaults, trial IDs)
  int jobs = 0;
  bool progress = true;
  std::uint64_t resampling_seed = 2017;  ///< of the reports (stats::kDefaultSeed)
};
/// Runs each sweep of `plan`'s claims into SweepDir (resuming finished trials; a sweep whose
/// trials changed, e.g. after a change of a config, starts afresh there) and writes its report
/// (cells.csv, summary.md, plots).
/// @throws what sweep::LoadSweep, RunSweep and WriteReport throw; core::InternalError when
///         trials failed or the run was interrupted.
void RunClaimSweeps(const ClaimsFile& claims, const std::string& plan,
                    const std::filesystem::path& results, const SweepRunOptions& options);

/// A claim judged.
struct Verdict {
  Claim claim;          ///< a copy: a report outlives the claims file it came from
  bool applies = true;  ///< false: not a claim of this plan (skipped)
  bool pass = false;
  double value = NAN, lo = NAN, hi = NAN;  ///< the statistic and its interval (NaN: none)
  double other_lo = NAN, other_hi = NAN;   ///< the row bounds' other interval
  std::string source;                      ///< the table file read
  std::string reason;                      ///< why it failed, when it did
};
struct CheckReport {
  std::string plan;
  std::vector<Verdict> verdicts;
  int passed = 0, failed = 0, skipped = 0;
};

/// Judges every claim of `plan` on the tables under `results` (table1.csv, table2.csv and
/// SweepDir(results, name)/cells.csv).
/// @throws core::MissingInputError (66) for a table that is not there; core::FileFormatError
///         (65) for a malformed table; core::ConfigError (65) at the claim's `where` when it
///         selects no row or several, or names a column the table does not have.
CheckReport CheckClaims(const ClaimsFile& claims, const std::filesystem::path& results,
                        const std::string& plan);

/// One line per verdict: `PASS id: statistic v [lo, hi] below b — says` (FAIL with the reason).
std::string VerdictLine(const Verdict& v);
/// Writes `claims.md` (a table of every claim, its interval and verdict) and `claims.csv` into
/// `dir`.
void WriteClaimsReport(const CheckReport& report, const std::filesystem::path& dir);

}  // namespace teleassist::claims
