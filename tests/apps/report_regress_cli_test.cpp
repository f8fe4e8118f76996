// `teleassist report` and `teleassist regress` on damaged inputs, run as a user would (the built
// program): a wrong JSON type in a trial's metrics names the key, and a NaN in a regression
// baseline is bad data (65), found before any trial runs, never a regression (1).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "teleassist/core/atomic_file.hpp"
#include "teleassist/experiments/trial.hpp"
#include "testing.hpp"

namespace teleassist {
namespace {

namespace fs = std::filesystem;
using testing::RunShell;
using testing::ShellQuote;
using testing::ShellResult;

ShellResult RunCli(const std::vector<std::string>& args) {
  std::string command = ShellQuote(TELEASSIST_PROGRAM);
  for (const std::string& a : args) command.append(" ").append(ShellQuote(a));
  return RunShell(command);
}

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(ReportCli, AWrongJsonTypeInATrialsMetricsNamesTheKey) {
  const fs::path dir = testing::MakeTempDir("report_types");
  core::WriteFileAtomically(dir / "sweep.json",
                            R"({"name": "s", "keys": [], "random_keys": [],
                                "trials": [{"index": 0, "id": "0123456789abcdef", "varied": {}}]})");
  fs::create_directories(dir / "0123456789abcdef");
  core::WriteFileAtomically(dir / "0123456789abcdef" / "metrics.json",
                            R"({"complete": true, "success": false, "end_error_m": "0.2"})");
  experiments::WriteOutputsManifest(dir / "0123456789abcdef");  // complete, but bad data
  const ShellResult r = RunCli({"report", dir.string()});
  EXPECT_EQ(r.code, 65) << r.err;
  EXPECT_TRUE(Contains(r.err,
                       "0123456789abcdef/metrics.json:/end_error_m: expected a number, got "
                       "string"))
      << r.err;
}

/// A copy of the committed regression baseline (its base config's model paths still resolve:
/// nothing is loaded before the baseline is checked).
fs::path CopyBaseline(const std::string& label) {
  const fs::path dir = testing::MakeTempDir(label) / "regress";
  fs::copy(testing::SourceDir() / "tests/baselines/regress", dir, fs::copy_options::recursive);
  return dir;
}

/// `text` with its first `from` replaced by `to`.
std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST(RegressCli, ANanInTheBaselineIsBadDataFoundBeforeAnyTrialRuns) {
  // a metric: the end error of trial 1 (line 3)
  fs::path dir = CopyBaseline("regress_nan_metric");
  std::string metrics = core::ReadFile(dir / "metrics.csv");
  const std::size_t line3 = metrics.find('\n', metrics.find('\n') + 1) + 1;
  const std::string row = metrics.substr(line3, metrics.find('\n', line3) - line3);
  std::vector<std::string> fields;
  for (std::size_t at = 0, comma; at <= row.size(); at = comma + 1) {
    comma = std::min(row.find(',', at), row.size());
    fields.push_back(row.substr(at, comma - at));
  }
  fields[8] =
      "nan";  // index,id,mode,seed,complete,success,completion_time_s,sim_time_s,end_error_m
  std::string broken;
  for (const std::string& f : fields) broken += (broken.empty() ? "" : ",") + f;
  core::WriteFileAtomically(dir / "metrics.csv", metrics.replace(line3, row.size(), broken));
  const fs::path out = dir.parent_path() / "out";
  ShellResult r = RunCli({"regress", dir.string(), "--out", out.string(), "--quiet"});
  EXPECT_EQ(r.code, 65) << r.out << r.err;
  EXPECT_TRUE(Contains(r.err, "metrics.csv:3: column 'end_error_m': nan is not a finite number"))
      << r.err;
  EXPECT_FALSE(fs::exists(out / "sweep.json")) << "trials ran before the baseline was checked";

  // a sampled trajectory
  dir = CopyBaseline("regress_nan_trajectory");
  const std::string trajectory = core::ReadFile(dir / "trajectories/5.csv");
  core::WriteFileAtomically(dir / "trajectories/5.csv",
                            Replace(trajectory, "\n0.10000000000000007,", "\n-inf,"));
  r = RunCli({"regress", dir.string(), "--out", out.string(), "--quiet"});
  EXPECT_EQ(r.code, 65) << r.out << r.err;
  EXPECT_TRUE(Contains(r.err, "trajectories/5.csv:3: column 't': not a finite number")) << r.err;
  EXPECT_FALSE(fs::exists(out / "sweep.json"));

  // an index that is not one
  dir = CopyBaseline("regress_bad_index");
  core::WriteFileAtomically(dir / "metrics.csv",
                            Replace(core::ReadFile(dir / "metrics.csv"), "\n1,", "\nx1,"));
  r = RunCli({"regress", dir.string(), "--out", out.string(), "--quiet"});
  EXPECT_EQ(r.code, 65) << r.out << r.err;
  EXPECT_TRUE(Contains(r.err, "metrics.csv:3: column 'index': not a number ('x1')")) << r.err;
}

}  // namespace
}  // namespace teleassist
