// Claims (claims.hpp): the claims file's errors name their place; every bound judged on the
// interval, on tables written here (RFC 4180 quoting, numeric matching); a selection of no row or
// several is a claims-file error; and every claim of configs/claims.yaml can fail: judged on a
// table whose interval is on the wrong side of its bound, it fails (none is true whatever the
// data), and on the right side it passes.
#include "teleassist/claims/claims.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <string>

#include "teleassist/core/atomic_file.hpp"
#include "teleassist/core/error.hpp"
#include "testing.hpp"

namespace teleassist::claims {
namespace {

namespace fs = std::filesystem;

fs::path Write(const fs::path& dir, const std::string& name, const std::string& text) {
  fs::create_directories((dir / name).parent_path());
  core::WriteFileAtomically(dir / name, text);
  return dir / name;
}

// the message of the ConfigError that loading `yaml` throws
std::string LoadError(const std::string& yaml) {
  const fs::path dir = testing::MakeTempDir("claims_load");
  Write(dir, "sweep.yaml", "name: s\n");
  try {
    LoadClaims(Write(dir, "claims.yaml", yaml));
  } catch (const core::ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

constexpr const char* kOneClaim =
    "claims:\n"
    "  - id: a\n"
    "    says: a below 1\n"
    "    table: table2\n"
    "    where: {task: valve, mode: ac}\n"
    "    statistic: ratio_to_dc\n";

TEST(ClaimsFile, ErrorsNameThePlaceAndTheProblem) {
  EXPECT_NE(LoadError(std::string(kOneClaim) + "    below: 1\n    above: 2\n")
                .find("claims.yaml:2:5: claims[0]: needs exactly one bound"),
            std::string::npos)
      << LoadError(std::string(kOneClaim) + "    below: 1\n    above: 2\n");
  EXPECT_NE(LoadError(kOneClaim).find("needs exactly one bound"), std::string::npos);
  const std::string unknown = LoadError(std::string(kOneClaim) + "    below: 1\n    belwo: 1\n");
  EXPECT_NE(unknown.find("claims.yaml:8:5"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("belwo"), std::string::npos) << unknown;
  std::string stat = kOneClaim;
  stat.replace(stat.find("ratio_to_dc"), 11, "time_ratio_to_dc");
  const std::string s = LoadError(stat + "    below: 1\n");
  EXPECT_NE(s.find("claims.yaml:6:16"), std::string::npos) << s;
  EXPECT_NE(s.find("unknown statistic 'time_ratio_to_dc' of table2 (known: ratio_to_dc,"),
            std::string::npos)
      << s;
  std::string table = kOneClaim;
  table.replace(table.find("table2"), 6, "sweep:delay");
  table.replace(table.find("ratio_to_dc"), 11, "time_ratio_to_dc");
  EXPECT_NE(LoadError(table + "    below: 1\n").find("no sweep 'delay' under sweeps"),
            std::string::npos)
      << LoadError(table + "    below: 1\n");
  EXPECT_NE(LoadError(std::string(kOneClaim) + "    below: 1\n" + std::string(kOneClaim).substr(8) +
                      "    below: 1\n")
                .find("claim id 'a' is used twice"),
            std::string::npos);
  EXPECT_NE(LoadError(std::string(kOneClaim) + "    below: 1\n    plans: [fast]\n")
                .find("expected quick or full, got 'fast'"),
            std::string::npos);
  EXPECT_NE(LoadError("sweeps: [{name: s, file: nothere.yaml}]\n" + std::string(kOneClaim) +
                      "    below: 1\n")
                .find("claims.yaml:1:26: sweeps[0].file: no such file"),
            std::string::npos)
      << LoadError("sweeps: [{name: s, file: nothere.yaml}]\n" + std::string(kOneClaim) +
                   "    below: 1\n");
  try {
    LoadClaims(testing::MakeTempDir("claims_missing") / "claims.yaml");
    FAIL();
  } catch (const core::MissingInputError&) {
  }
}

// a results folder with a table2.csv of one row per (task, mode): ratio_to_dc [lo, hi]
fs::path Results(const std::map<std::string, std::tuple<double, double, double>>& ac_rows) {
  const fs::path dir = testing::MakeTempDir("claims_results");
  std::string csv =
      "task,mode,ratio_to_dc,ratio_lo,ratio_hi,trials,successes,success_lo,success_hi,"
      "note\n";
  for (const auto& [task, r] : ac_rows) {
    const auto [v, lo, hi] = r;
    csv += task + ",ac," + std::to_string(v) + "," + std::to_string(lo) + "," + std::to_string(hi) +
           ",10,9,0.6,0.98,\"a, quoted \"\"note\"\"\"\n";
  }
  Write(dir, "table2.csv", csv);
  return dir;
}

CheckReport CheckOne(const std::string& bound_yaml, const fs::path& results) {
  const fs::path dir = testing::MakeTempDir("claims_file");
  return CheckClaims(LoadClaims(Write(dir, "claims.yaml", std::string(kOneClaim) + bound_yaml)),
                     results, "quick");
}

TEST(ClaimsCheck, EveryBoundOnTheInterval) {
  const fs::path r = Results({{"valve", {0.8, 0.7, 0.95}}, {"target", {1.1, 0.9, 1.3}}});
  const auto pass = [&](const std::string& bound) {
    const CheckReport c = CheckOne(bound, r);
    EXPECT_EQ(c.passed + c.failed, 1);
    return c.passed == 1;
  };
  EXPECT_TRUE(pass("    below: 1\n"));     // hi 0.95 < 1
  EXPECT_FALSE(pass("    below: 0.9\n"));  // the point 0.8 is below, the interval is not
  EXPECT_TRUE(pass("    above: 0.6\n"));
  EXPECT_FALSE(pass("    above: 0.75\n"));
  EXPECT_TRUE(pass("    not_below: 0.9\n"));  // hi >= 0.9
  EXPECT_FALSE(pass("    not_below: 1\n"));
  EXPECT_TRUE(pass("    not_above: 0.75\n"));
  EXPECT_FALSE(pass("    not_above: 0.6\n"));
  EXPECT_TRUE(pass("    contains: 0.9\n"));
  EXPECT_FALSE(pass("    contains: 1\n"));
  EXPECT_FALSE(pass("    below_row: {where: {task: target, mode: ac}}\n"));  // 0.95 >= 0.9
  const fs::path apart = Results({{"valve", {0.8, 0.7, 0.85}}, {"target", {1.1, 0.9, 1.3}}});
  EXPECT_EQ(CheckOne("    below_row: {where: {task: target, mode: ac}}\n", apart).passed, 1);
  EXPECT_EQ(CheckOne("    above_row: {where: {task: target, mode: ac}}\n", apart).passed, 0);
  const CheckReport c = CheckOne("    below: 1\n", r);
  EXPECT_EQ(c.verdicts[0].value, 0.8);
  EXPECT_EQ(c.verdicts[0].lo, 0.7);
  EXPECT_EQ(c.verdicts[0].hi, 0.95);
  EXPECT_NE(VerdictLine(c.verdicts[0]).find("PASS a: ratio_to_dc 0.8 [0.7, 0.95] below 1"),
            std::string::npos)
      << VerdictLine(c.verdicts[0]);
}

TEST(ClaimsCheck, NoIntervalFailsAndSelectionsMustBeUnique) {
  const fs::path dir = testing::MakeTempDir("claims_results");
  Write(dir, "table2.csv",
        "task,mode,ratio_to_dc,ratio_lo,ratio_hi\nvalve,ac,0.5,,\nvalve,sc,1,0.9,1.1\n"
        "valve,sc,1,0.9,1.1\n");
  const CheckReport c = CheckOne("    below: 1\n", dir);
  EXPECT_EQ(c.failed, 1);  // a point value of 0.5 without an interval is not a result
  EXPECT_NE(VerdictLine(c.verdicts[0]).find("no interval"), std::string::npos);
  std::string two = kOneClaim;
  two.replace(two.find("mode: ac"), 8, "mode: sc");
  try {
    CheckClaims(LoadClaims(Write(dir, "c.yaml", two + "    below: 1\n")), dir, "quick");
    FAIL();
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("c.yaml:5:12: claims[0].where: task=valve, mode=sc "
                                         "selects 2 rows"),
              std::string::npos)
        << e.what();
  }
  std::string none = kOneClaim;
  none.replace(none.find("mode: ac"), 8, "mode: xx");
  EXPECT_THROW(CheckClaims(LoadClaims(Write(dir, "d.yaml", none + "    below: 1\n")), dir, "quick"),
               core::ConfigError);
  // a claim of another plan is skipped, not judged; a missing table is a missing input
  const CheckReport full =
      CheckClaims(LoadClaims(Write(dir, "e.yaml",
                                   std::string(kOneClaim) + "    below: 1\n    plans: [full]\n")),
                  dir, "quick");
  EXPECT_EQ(full.skipped, 1);
  EXPECT_EQ(full.passed + full.failed, 0);
  EXPECT_THROW(CheckOne("    below: 1\n", testing::MakeTempDir("claims_empty")),
               core::MissingInputError);
}

TEST(ClaimsCheck, NumbersMatchAsNumbersAndQuotedFieldsRead) {
  const fs::path dir = testing::MakeTempDir("claims_sweep");
  Write(dir, "s.yaml", "name: s\n");
  Write(dir, "out/sweeps/s/cells.csv",
        "cell,uplink.delay_s+downlink.delay_s,assistance.mode,\"perception\",time_ratio_to_dc,"
        "time_ratio_lo,time_ratio_hi\n0,0.25,ac,\"[0.07, 0, 0]\",1.5,1.4,1.6\n"
        "1,2,ac,\"[0.07, 0, 0]\",0.55,0.5,0.6\n");
  const fs::path claims = Write(dir, "claims.yaml",
                                "sweeps: [{name: s, file: s.yaml}]\n"
                                "claims:\n"
                                "  - id: lead\n"
                                "    says: grows\n"
                                "    table: sweep:s\n"
                                "    where: {uplink.delay_s+downlink.delay_s: 2.0, "
                                "assistance.mode: ac, perception: '[0.07, 0, 0]'}\n"
                                "    statistic: time_ratio_to_dc\n"
                                "    below_row: {where: {uplink.delay_s+downlink.delay_s: 0.25, "
                                "assistance.mode: ac}}\n");
  const CheckReport c = CheckClaims(LoadClaims(claims), dir / "out", "full");
  ASSERT_EQ(c.passed, 1) << VerdictLine(c.verdicts[0]);
  EXPECT_EQ(c.verdicts[0].other_lo, 1.4);
  WriteClaimsReport(c, dir);
  EXPECT_NE(
      core::ReadFile(dir / "claims.csv").find("lead,pass,time_ratio_to_dc,0.55,0.5,0.6,1.4,1.6"),
      std::string::npos)
      << core::ReadFile(dir / "claims.csv");
}

// the interval that passes or fails claim c (a row bound: this row's interval; the other's is
// [10, 11] for below_row and [-11, -10] for above_row)
std::tuple<double, double, double> Interval(const Claim& c, bool pass) {
  const double b = c.value;
  switch (c.bound) {
    case Bound::kBelow:
      return pass ? std::tuple{b - 2, b - 3, b - 1} : std::tuple{b, b - 1, b + 1};
    case Bound::kAbove:
      return pass ? std::tuple{b + 2, b + 1, b + 3} : std::tuple{b, b - 1, b + 1};
    case Bound::kNotBelow:
      return pass ? std::tuple{b, b - 1, b + 1} : std::tuple{b - 2, b - 3, b - 1};
    case Bound::kNotAbove:
      return pass ? std::tuple{b, b - 1, b + 1} : std::tuple{b + 2, b + 1, b + 3};
    case Bound::kContains:
      return pass ? std::tuple{b, b - 1, b + 1} : std::tuple{b + 2, b + 1, b + 3};
    case Bound::kBelowRow:
      return pass ? std::tuple{0.0, -1.0, 1.0} : std::tuple{10.0, 9.5, 10.5};
    case Bound::kAboveRow:
      return pass ? std::tuple{0.0, -1.0, 1.0} : std::tuple{-10.0, -10.5, -9.5};
  }
  return {};
}

std::string Row(const std::vector<std::string>& columns, const RowSelection& where,
                const StatisticColumns& s, std::tuple<double, double, double> v) {
  std::string line;
  for (const std::string& col : columns) {
    std::string field = "x";
    for (const auto& [k, val] : where.where)
      if (k == col) field = "\"" + val + "\"";
    const auto [value, lo, hi] = v;
    if (col == s.value) field = std::to_string(value);
    if (col == s.lo) field = std::to_string(lo);
    if (col == s.hi) field = std::to_string(hi);
    if (col == "trials") field = "100";
    if (col == "successes") field = std::to_string(100.0 * value);
    line += (line.empty() ? "" : ",") + field;
  }
  return line + "\n";
}

// Each claim of configs/claims.yaml judged on a table holding only its row(s): the interval on
// the wrong side of its bound fails it, on the right side passes it.
TEST(ClaimsCheck, EveryCommittedClaimCanFail) {
  const ClaimsFile file = LoadClaims(testing::SourceDir() / "configs/claims.yaml");
  ASSERT_GE(file.claims.size(), 10u);
  for (const Claim& c : file.claims) {
    for (const bool pass : {true, false}) {
      const fs::path dir = testing::MakeTempDir("claims_each");
      const std::string kind = c.table.rfind("sweep:", 0) == 0 ? "sweep" : c.table;
      const std::vector<StatisticColumns>& known = Statistics(kind);
      const StatisticColumns s = *std::find_if(
          known.begin(), known.end(), [&](const auto& k) { return k.name == c.statistic; });
      std::set<std::string> cols = {s.lo, s.hi, "trials", "successes"};
      if (!s.value.empty()) cols.insert(s.value);
      for (const auto& [k, v] : c.row.where) cols.insert(k);
      for (const auto& [k, v] : c.other.where) cols.insert(k);
      const std::vector<std::string> columns(cols.begin(), cols.end());
      std::string csv;
      for (const std::string& col : columns) csv += (csv.empty() ? "" : ",") + col;
      csv += "\n" + Row(columns, c.row, s, Interval(c, pass));
      if (c.bound == Bound::kBelowRow) csv += Row(columns, c.other, s, {10.5, 10.0, 11.0});
      if (c.bound == Bound::kAboveRow) csv += Row(columns, c.other, s, {-10.5, -11.0, -10.0});
      const fs::path table = kind == "sweep" ? SweepDir(dir, c.table.substr(6)) / "cells.csv"
                                             : dir / (c.table + ".csv");
      Write(table.parent_path(), table.filename().string(), csv);
      ClaimsFile one = file;
      one.claims = {c};
      const CheckReport r = CheckClaims(one, dir, c.plans.front());
      EXPECT_EQ(r.passed, pass ? 1 : 0) << c.id << ": " << VerdictLine(r.verdicts[0]) << "\n"
                                        << csv;
    }
  }
}

}  // namespace
}  // namespace teleassist::claims
