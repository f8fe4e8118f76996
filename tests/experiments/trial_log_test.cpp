// trajectory.csv as the trial log writes it (trial_log.hpp): every value in the text
// core::FormatNumber gives (shortest round-trip), the log.columns selection, and the log section's
// errors at their place.
#include "trial_log.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <sstream>

#include "teleassist/core/config.hpp"
#include "teleassist/core/csv.hpp"
#include "teleassist/core/error.hpp"
#include "testing.hpp"

namespace teleassist::experiments::internal {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> Lines(const fs::path& file) {
  std::istringstream in(core::ReadFile(file));
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// a row whose every value is a hard case for a number formatter
TrajectoryRow HardRow(const Eigen::VectorXd& joints, const Eigen::VectorXd& occupancy) {
  TrajectoryRow r;
  r.t = 0.1 + 0.2;  // 0.30000000000000004
  r.mode = 3;
  r.cmd.p << 1e-5, 1e16, 123456789012345680.0;
  r.cmd.q << -0.0, 5e-324, std::numeric_limits<double>::max(), 1.0 / 3.0;
  r.sent.p << 100000000, 1e21, -2.5e-7;
  r.uplink_age_s = 0.25;
  r.master_q = r.master_qd = r.master_tau = r.remote_q = r.remote_qd = r.remote_tau = &joints;
  r.valve_angle = 1.5707963267948966;
  r.support_distance = 2.2250738585072014e-308;
  r.occupancy = &occupancy;
  return r;
}

std::vector<double> Values(const TrajectoryRow& r, int states) {
  std::vector<double> v = {r.t, double(r.mode), double(r.phase), 0, 0, 0};
  for (const core::Pose* X : {&r.cmd, &r.sent, &r.received}) {
    v.insert(v.end(), X->p.data(), X->p.data() + 3);
    v.insert(v.end(), X->q.data(), X->q.data() + 4);
  }
  v.push_back(r.uplink_age_s);
  v.push_back(r.downlink_age_s);
  for (const core::Pose* X : {&r.ref, &r.ee}) {
    v.insert(v.end(), X->p.data(), X->p.data() + 3);
    v.insert(v.end(), X->q.data(), X->q.data() + 4);
  }
  for (int k = 0; k < 6; ++k) v.insert(v.end(), r.master_q->data(), r.master_q->data() + 7);
  for (double x : {r.valve_angle, double(r.contacts), double(r.task), double(r.state), 0.0,
                   r.support_distance, r.vf_phase, r.alpha, r.ref_std_m}) {
    v.push_back(x);
  }
  v.insert(v.end(), r.occupancy->data(), r.occupancy->data() + states);
  return v;
}

TEST(TrialLog, EveryValueIsWrittenAsFormatNumberWritesIt) {
  const fs::path dir = testing::MakeTempDir("trial_log");
  Eigen::VectorXd joints(7);
  joints << 0.1, -1e-300, 7, 1e100, -123.456, 2.0 / 3.0, 9007199254740993.0;
  Eigen::VectorXd occupancy(3);
  occupancy << 0.5, 0.25, 1e-17;
  const TrajectoryRow row = HardRow(joints, occupancy);
  {
    TrialLog log(dir, 3, 1);
    log.Row(row);
    log.Row(row);
    log.Commit();
  }
  std::string expected;
  for (double v : Values(row, 3)) {
    if (!expected.empty()) expected += ',';
    expected += core::FormatNumber(v);
  }
  const std::vector<std::string> lines = Lines(dir / "trajectory.csv");
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[1], expected);
  EXPECT_EQ(lines[2], expected);  // the buffer kept between rows starts empty each time
  EXPECT_EQ(lines[1].substr(0, 22), "0.30000000000000004,3,");
}

TEST(TrialLog, ColumnsSelectsInFileOrderAndAlwaysKeepsTime) {
  const fs::path dir = testing::MakeTempDir("trial_log_columns");
  Eigen::VectorXd joints = Eigen::VectorXd::LinSpaced(7, 1, 7);
  Eigen::VectorXd occupancy = Eigen::VectorXd::Constant(2, 0.5);
  {
    TrialLog log(dir, 2, 1, {"valve_angle", "ee_*", "p_state_1"});
    log.Row(HardRow(joints, occupancy));
    log.Commit();
  }
  const std::vector<std::string> lines = Lines(dir / "trajectory.csv");
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0], "t,ee_x,ee_y,ee_z,ee_qw,ee_qx,ee_qy,ee_qz,valve_angle,p_state_1");
  EXPECT_EQ(lines[1], "0.30000000000000004,0,0,0,1,0,0,0,1.5707963267948966,0.5");
  EXPECT_EQ(TrajectoryColumnSelection(TrajectoryColumns(0, 0), {"*"}).size(),
            TrajectoryColumns(0, 0).size());
}

TrialOptions Parse(const std::string& yaml) {
  return ParseTrialConfig(core::ConfigNode::Parse(yaml, "trial.yaml"), testing::SourceDir());
}

std::string ErrorOf(const std::string& yaml) {
  try {
    Parse(yaml);
  } catch (const core::ConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(TrialLog, LogSectionReadsBackAndRefusesBadValuesAtTheirPlace) {
  const TrialOptions o = Parse("log: {period_s: 0.05, columns: [ee_*, 'remote_*_q']}\n");
  EXPECT_EQ(o.log_period_s, 0.05);
  EXPECT_EQ(o.log_columns, (std::vector<std::string>{"ee_*", "remote_*_q"}));
  const TrialOptions again = ParseTrialConfig(
      core::ConfigNode::Parse(ResolvedConfigYaml(o), "resolved.yaml"), testing::SourceDir());
  EXPECT_EQ(ResolvedConfigYaml(again), ResolvedConfigYaml(o));
  EXPECT_EQ(Parse("log_period_s: 0.02\n").log_period_s, 0.02);  // the older name
  EXPECT_EQ(ErrorOf("log: {period_s: 0}\n"), "trial.yaml:1:17: log.period_s: 0 must be > 0");
  EXPECT_EQ(ErrorOf("log:\n  columns: [t, ee_x, eee_*]\n"),
            "trial.yaml:2:22: log.columns[2]: 'eee_*' matches no trajectory.csv column "
            "(docs/FORMATS.md lists them; '*' matches any run of characters, e.g. 'ee_*')");
  EXPECT_EQ(ErrorOf("log: {columns: []}\n"),
            "trial.yaml:1:16: log.columns: an empty list (t is always written; '*' selects every "
            "column)");
  EXPECT_NE(ErrorOf("log: {period: 1}\n").find("trial.yaml:1:7: unknown key 'log.period'"),
            std::string::npos);
  EXPECT_NE(ErrorOf("log_period_s: 0.1\nlog: {period_s: 0.1}\n").find("trial.yaml:1:15: "),
            std::string::npos);
}

}  // namespace
}  // namespace teleassist::experiments::internal
