// `teleassist regress`: re-run a baseline's trials, compare metrics and sampled trajectories.
#include "teleassist/sweep/regress.hpp"

#include <stdlib.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "teleassist/core/atomic_file.hpp"
#include "teleassist/core/config.hpp"
#include "teleassist/core/csv.hpp"
#include "teleassist/core/error.hpp"
#include "teleassist/sweep/report.hpp"
#include "teleassist/sweep/runner.hpp"

namespace teleassist::sweep {
namespace {

namespace fs = std::filesystem;

constexpr double kTrajectoryPeriodS = 0.1;  // sampled trajectory: small files, 10 samples per s
const std::vector<std::string> kTrajectoryColumns = {"t", "ee_x", "ee_y", "ee_z", "valve_angle"};

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  for (const char c : line) {
    if (c == ',') {
      out.push_back(field);
      field.clear();
    } else if (c != '\r') {
      field += c;
    }
  }
  out.push_back(field);
  return out;
}

/// metrics.csv of a baseline: index -> (id, metric -> value).
struct BaselineRow {
  std::string id;
  std::map<std::string, double> metrics;
};

/// A field of a baseline file as a finite number; a NaN or an infinity is bad data in the
/// baseline (65), never a regression.
double FiniteField(const std::string& text, const std::string& file, int line,
                   const std::string& column) {
  double v = 0.0;
  if (!core::ParseNumber(text, &v)) {
    throw core::FileFormatError(
        file, std::to_string(line),
        "column '" + column + "': not a number ('" + core::EchoValue(text) + "')");
  }
  if (!std::isfinite(v)) {
    throw core::FileFormatError(file, std::to_string(line),
                                "column '" + column + "': " + text +
                                    " is not a finite number (a baseline records finite metrics: "
                                    "regress --update rewrites it)");
  }
  return v;
}

std::map<int, BaselineRow> ReadBaselineMetrics(const fs::path& file) {
  const std::string name = file.string();
  std::istringstream in(core::ReadFile(file));
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = SplitCsvLine(line);
  if (header.size() < 2 || header[0] != "index" || header[1] != "id") {
    throw core::FileFormatError(name, "1", "expected a header starting with index,id");
  }
  const auto& metrics = ReportMetrics();
  std::map<int, BaselineRow> rows;
  for (int n = 2; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    const std::vector<std::string> f = SplitCsvLine(line);
    if (f.size() != header.size()) {
      throw core::FileFormatError(
          name, std::to_string(n),
          std::to_string(f.size()) + " fields, the header has " + std::to_string(header.size()));
    }
    BaselineRow row;
    row.id = f[1];
    for (std::size_t c = 2; c < f.size(); ++c) {
      if (std::find(metrics.begin(), metrics.end(), header[c]) == metrics.end()) continue;
      row.metrics[header[c]] = FiniteField(f[c], name, n, header[c]);
    }
    const double index = FiniteField(f[0], name, n, "index");
    if (!(index >= 0 && index < 1e9 && index == std::floor(index))) {
      throw core::FileFormatError(name, std::to_string(n),
                                  "column 'index': " + f[0] + " is not a trial index");
    }
    if (!rows.emplace(static_cast<int>(index), row).second) {
      throw core::FileFormatError(name, std::to_string(n),
                                  "column 'index': trial " + f[0] + " is listed twice");
    }
  }
  return rows;
}

/// What a baseline holds, read and checked before any trial runs.
struct Baseline {
  std::map<int, BaselineRow> rows;
  std::map<int, Eigen::MatrixXd> trajectories;  ///< by trial index
};

Baseline ReadBaseline(const fs::path& dir) {
  Baseline b;
  b.rows = ReadBaselineMetrics(dir / "metrics.csv");
  for (const auto& [index, row] : b.rows) {
    // core::ReadCsv refuses NaN and infinity with the file and line
    b.trajectories[index] =
        core::ReadCsv(dir / "trajectories" / (std::to_string(index) + ".csv")).values;
  }
  return b;
}

/// A metrics.json value as a number (booleans as 0/1). @throws FileFormatError naming the key.
double MetricValue(const nlohmann::json& x, const fs::path& file, const std::string& key) {
  if (x.is_boolean()) return x.get<bool>() ? 1.0 : 0.0;
  if (!x.is_number()) {
    throw core::FileFormatError(file.string(), "/" + key,
                                std::string("expected a number, got ") + x.type_name());
  }
  return x.get<double>();
}

std::map<std::string, double> ReadMetrics(const fs::path& file) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(core::ReadFile(file));
  } catch (const nlohmann::json::exception& e) {
    throw core::FileFormatError(file.string(), "", std::string("not JSON: ") + e.what());
  }
  std::map<std::string, double> m;
  for (const std::string& key : ReportMetrics()) {
    if (j.is_object() && j.contains(key)) m[key] = MetricValue(j.at(key), file, key);
  }
  return m;
}

/// trajectory.csv of a trial, every kTrajectoryPeriodS.
Eigen::MatrixXd SampleTrajectory(const fs::path& file) {
  const core::CsvTable table = core::ReadCsv(file);
  const Eigen::VectorXd t = table.Column("t");
  const int rows = static_cast<int>(t.size());
  const double period = rows > 1 ? t(1) - t(0) : kTrajectoryPeriodS;
  const int stride = std::max(1, static_cast<int>(std::lround(kTrajectoryPeriodS / period)));
  const int samples = rows == 0 ? 0 : (rows - 1) / stride + 1;
  Eigen::MatrixXd out(samples, static_cast<Eigen::Index>(kTrajectoryColumns.size()));
  for (std::size_t c = 0; c < kTrajectoryColumns.size(); ++c) {
    const Eigen::VectorXd column = table.Column(kTrajectoryColumns[c]);
    for (int s = 0; s < samples; ++s) out(s, static_cast<Eigen::Index>(c)) = column(s * stride);
  }
  return out;
}

std::string Values(const SweepTrial& t) {
  std::string s;
  for (const KeyValue& kv : t.varied) s += (s.empty() ? "" : ", ") + kv.key + "=" + kv.value;
  return s;
}

}  // namespace

const std::vector<Tolerance>& RegressTolerances() {
  // The same build on the same machine reproduces every trial bit for bit; the tolerances admit
  // the last-bit differences of another compiler or libm (which move a threshold crossing by a
  // tick or two) while a controller change moves these by far more.
  static const std::vector<Tolerance> t = {
      {"complete", 0.0, "a diverged simulation is always a regression"},
      {"success", 0.0, "the task outcome must not change"},
      {"grasps", 0.0, "discrete events: a changed count is a changed behaviour"},
      {"mode_switches", 0.0, "discrete events"},
      {"completion_time_s", 0.02,
       "20 control ticks: a success threshold crossed a little earlier or later"},
      {"sim_time_s", 0.02, "follows the completion time"},
      {"end_error_m", 1e-3, "1 mm, a tenth of the success tolerances"},
      {"final_valve_angle_rad", 5e-3, "0.3 deg, a tenth of the open-angle tolerance"},
      {"max_torque_fraction", 0.01, "1 % of a joint's torque limit"},
      {"trajectory_ee_m", 2e-3, "2 mm anywhere along the path, sampled every 0.1 s"},
      {"trajectory_valve_rad", 5e-3, "0.3 deg of the valve angle along the path"},
  };
  return t;
}

RegressResult RunRegress(const RegressOptions& options) {
  if (options.update && !options.set.empty()) {
    throw core::UsageError("regress: --update records the baseline as is; it takes no --set");
  }
  const fs::path sweep_file = options.baseline / "sweep.yaml";
  const Sweep sweep = LoadSweep(sweep_file, options.source_dir, options.set);
  // bad data in the baseline is found before minutes of trials run
  const Baseline recorded = options.update ? Baseline{} : ReadBaseline(options.baseline);

  RegressResult result;
  result.trials = static_cast<int>(sweep.trials.size());
  result.out_dir = options.out_dir;
  if (result.out_dir.empty()) {
    std::string pattern = (fs::temp_directory_path() / "teleassist-regress-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) {
      throw core::IoError(pattern, "cannot create a temporary folder");
    }
    result.out_dir = pattern;
  }
  RunOptions run;
  run.program = options.program;
  run.out_dir = result.out_dir;
  run.jobs = options.jobs;
  run.resume = false;
  run.progress = options.progress;
  const RunSummary ran = RunSweep(sweep, run);
  if (ran.interrupted) throw core::Error(static_cast<core::ExitCode>(130), "regress: interrupted");
  for (const std::string& f : ran.failures) result.regressions.push_back("trial failed: " + f);

  const std::vector<Tolerance>& tolerances = RegressTolerances();
  if (options.update) {
    if (!ran.failures.empty()) {
      throw core::InternalError(
          "regress --update: " + std::to_string(ran.failures.size()) +
          " trial(s) failed, the baseline is unchanged: " + ran.failures.front());
    }
    std::ostringstream csv;
    csv << "index,id";
    for (const std::string& k : sweep.keys) csv << ',' << k;
    for (const std::string& m : ReportMetrics()) csv << ',' << m;
    csv << '\n';
    std::error_code ec;
    fs::create_directories(options.baseline / "trajectories", ec);
    for (const SweepTrial& t : sweep.trials) {
      const std::map<std::string, double> m = ReadMetrics(result.out_dir / t.id / "metrics.json");
      csv << t.index << ',' << t.id;
      for (const KeyValue& kv : t.varied) csv << ',' << kv.value;
      for (const std::string& key : ReportMetrics()) {
        csv << ',' << core::FormatNumber(m.count(key) ? m.at(key) : NAN);
      }
      csv << '\n';
      const Eigen::MatrixXd traj = SampleTrajectory(result.out_dir / t.id / "trajectory.csv");
      std::ostringstream tcsv;
      core::WriteCsvHeader(tcsv, kTrajectoryColumns);
      for (Eigen::Index r = 0; r < traj.rows(); ++r)
        core::WriteCsvRow(tcsv, traj.row(r).transpose());
      core::WriteFileAtomically(
          options.baseline / "trajectories" / (std::to_string(t.index) + ".csv"), tcsv.str());
    }
    core::WriteFileAtomically(options.baseline / "metrics.csv", csv.str());
    result.updated = true;
    return result;
  }

  const std::map<int, BaselineRow>& baseline = recorded.rows;
  if (baseline.size() != sweep.trials.size()) {
    result.regressions.push_back("the baseline records " + std::to_string(baseline.size()) +
                                 " trials, the sweep has " + std::to_string(sweep.trials.size()) +
                                 " (regress --update after changing sweep.yaml)");
  }
  for (const SweepTrial& t : sweep.trials) {
    const std::string who = "trial " + std::to_string(t.index) + " (" + Values(t) + ")";
    const auto b = baseline.find(t.index);
    if (b == baseline.end()) {
      result.regressions.push_back(who + ": not in the baseline");
      continue;
    }
    if (!TrialComplete(result.out_dir, t.id)) continue;  // failed: already listed
    if (b->second.id != t.id) {
      result.notes.push_back(who + ": trial config differs from the baseline's (ID " +
                             b->second.id + " -> " + t.id + ")");
    }
    const std::map<std::string, double> now = ReadMetrics(result.out_dir / t.id / "metrics.json");
    for (const Tolerance& tol : tolerances) {
      if (tol.metric.rfind("trajectory_", 0) == 0) continue;
      const auto old_it = b->second.metrics.find(tol.metric);
      const auto new_it = now.find(tol.metric);
      if (old_it == b->second.metrics.end() || new_it == now.end()) continue;
      const double d = std::abs(new_it->second - old_it->second);
      if (!(d <= tol.abs)) {
        result.regressions.push_back(
            who + ": " + tol.metric + " " + core::FormatNumber(old_it->second) + " -> " +
            core::FormatNumber(new_it->second) + " (|diff| " + core::FormatNumber(d) + " > " +
            core::FormatNumber(tol.abs) + ")");
      }
    }
    const Eigen::MatrixXd& old_traj = recorded.trajectories.at(t.index);
    const Eigen::MatrixXd new_traj = SampleTrajectory(result.out_dir / t.id / "trajectory.csv");
    const Eigen::Index n = std::min(old_traj.rows(), new_traj.rows());
    double worst_ee = 0.0, worst_valve = 0.0, at_ee = 0.0, at_valve = 0.0;
    for (Eigen::Index r = 0; r < n; ++r) {
      const double ee = (new_traj.row(r).segment<3>(1) - old_traj.row(r).segment<3>(1)).norm();
      const double valve = std::abs(new_traj(r, 4) - old_traj(r, 4));
      if (ee > worst_ee) worst_ee = ee, at_ee = old_traj(r, 0);
      if (valve > worst_valve) worst_valve = valve, at_valve = old_traj(r, 0);
    }
    if (old_traj.rows() != new_traj.rows()) {
      result.regressions.push_back(who + ": trajectory samples " + std::to_string(old_traj.rows()) +
                                   " -> " + std::to_string(new_traj.rows()) +
                                   " (the trial ended elsewhere)");
    }
    const double tol_ee = tolerances[tolerances.size() - 2].abs;
    const double tol_valve = tolerances.back().abs;
    if (!(worst_ee <= tol_ee)) {
      result.regressions.push_back(who + ": trajectory end-effector position differs by " +
                                   core::FormatNumber(1e3 * worst_ee) +
                                   " mm at t = " + core::FormatNumber(at_ee) + " s (> " +
                                   core::FormatNumber(1e3 * tol_ee) + " mm)");
    }
    if (!(worst_valve <= tol_valve)) {
      result.regressions.push_back(who + ": trajectory valve angle differs by " +
                                   core::FormatNumber(worst_valve) +
                                   " rad at t = " + core::FormatNumber(at_valve) + " s (> " +
                                   core::FormatNumber(tol_valve) + " rad)");
    }
  }
  return result;
}

}  // namespace teleassist::sweep
