#pragma once
/// @file
/// `teleassist regress <baseline-dir>`: re-runs the trials a baseline recorded and compares their
/// metrics and sampled trajectories with stated tolerances. A baseline folder (docs/FORMATS.md):
///
///   sweep.yaml               a sweep file (its base config usually beside it)
///   metrics.csv              index, id, swept values, ReportMetrics() of every trial
///   trajectories/<index>.csv t, ee_x, ee_y, ee_z, valve_angle of the trial every 0.1 s
///
/// Trials are matched by index (so a `--set` perturbation, which changes the IDs, still compares
/// against the same conditions); a changed ID is a note, a metric outside its tolerance a
/// regression.

#include <filesystem>
#include <string>
#include <vector>

#include "teleassist/sweep/sweep.hpp"

namespace teleassist::sweep {

/// One compared quantity and its tolerance (absolute).
struct Tolerance {
  std::string metric;
  double abs = 0.0;
  const char* reason = "";
};
/// The metric tolerances, then "trajectory ee position (m)" and "trajectory valve angle (rad)".
const std::vector<Tolerance>& RegressTolerances();

struct RegressOptions {
  std::filesystem::path baseline;    ///< the baseline folder
  std::filesystem::path program;     ///< the `teleassist` executable
  std::filesystem::path source_dir;  ///< the project's folder
  std::filesystem::path out_dir;     ///< where the trials run; empty: a fresh folder under /tmp
  int jobs = 0;
  bool update = false;        ///< rewrite metrics.csv and trajectories/ from this run
  std::vector<KeyValue> set;  ///< trial-config settings applied to every trial
  bool progress = true;
};

struct RegressResult {
  int trials = 0;
  std::vector<std::string> regressions;  ///< "trial i (values): metric old → new (|Δ| d > tol)"
  std::vector<std::string> notes;        ///< changed IDs, and the like
  std::filesystem::path out_dir;
  bool updated = false;
};

/// @throws core::MissingInputError / ConfigError for a bad baseline; core::UsageError for
///         `update` with `set`; core::InternalError when trials fail to run (with update).
RegressResult RunRegress(const RegressOptions& options);

}  // namespace teleassist::sweep
