// `teleassist report`'s statistics on a synthetic sweep folder (manifest and metrics.json written
// here, no simulation): cells, Wilson intervals, the pairing of each mode with the dc trial of
// equal other swept values (seed included) and its failure counts, the ratio and the Wilcoxon
// test against module stats on the same pairs, replicate keys, and byte-identical outputs for one
// resampling seed.
#include "teleassist/sweep/report.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "teleassist/core/atomic_file.hpp"
#include "teleassist/core/error.hpp"
#include "teleassist/stats/proportion.hpp"
#include "teleassist/stats/wilcoxon.hpp"
#include "testing.hpp"

namespace teleassist::sweep {
namespace {

namespace fs = std::filesystem;

constexpr int kSeeds = 12;

// dc succeeds except seed 5; sc takes 0.8 of dc's time (plus a seed-dependent wobble); ac fails
// on every fourth seed
bool Succeeds(const std::string& mode, int seed) {
  return mode == "dc" ? seed != 5 : mode == "ac" ? seed % 4 != 0 : true;
}
double Time(const std::string& mode, int seed, double delay) {
  const double dc = 10.0 + 0.3 * seed + 2.0 * delay;
  if (mode == "dc") return dc;
  return (mode == "sc" ? 0.8 : 1.1) * dc + 0.05 * ((seed * 7) % 5 - 2);
}

// a sweep folder over delay × mode × [operator ×] seed, with metrics.json per trial
fs::path MakeSweep(const std::string& label, bool operators) {
  const fs::path dir = testing::MakeTempDir(label);
  nlohmann::ordered_json m;
  m["format"] = "teleassist-sweep/1";
  m["name"] = label;
  m["keys"] =
      operators ? std::vector<std::string>{"uplink.delay_s", "assistance.mode", "operator", "seed"}
                : std::vector<std::string>{"uplink.delay_s", "assistance.mode", "seed"};
  m["random_keys"] = std::vector<std::string>{};
  nlohmann::ordered_json trials = nlohmann::ordered_json::array();
  int index = 0;
  for (const char* delay : {"0.5", "1"}) {
    for (const char* mode : {"dc", "sc", "ac"}) {
      for (int op = 1; op <= (operators ? 2 : 1); ++op) {
        for (int seed = 1; seed <= kSeeds; ++seed) {
          std::string id = "t";
          id += std::to_string(index);
          nlohmann::ordered_json t;
          t["index"] = index++;
          t["id"] = id;
          t["varied"] = {
              {"uplink.delay_s", delay}, {"assistance.mode", mode}, {"seed", std::to_string(seed)}};
          if (operators) t["varied"]["operator"] = std::to_string(op);
          trials.push_back(t);
          const bool ok = Succeeds(mode, seed + op - 1);
          nlohmann::json metrics = {
              {"complete", true},
              {"success", ok},
              {"completion_time_s", ok ? Time(mode, seed + op - 1, std::stod(delay)) : -1.0},
              {"end_error_m", 0.001 * seed},
              {"trajectory_rmse_m", -1.0}};
          fs::create_directories(dir / id);
          core::WriteFileAtomically(dir / id / "metrics.json", metrics.dump());
        }
      }
    }
  }
  m["trials"] = trials;
  core::WriteFileAtomically(dir / "sweep.json", m.dump(2));
  return dir;
}

// cells.csv as maps from column name to text, one per row
std::vector<std::map<std::string, std::string>> ReadCells(const fs::path& dir) {
  std::stringstream in(core::ReadFile(dir / "cells.csv"));
  std::string line;
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    std::stringstream l(line);
    std::string f;
    while (std::getline(l, f, ',')) fields.push_back(f);
    if (line.back() == ',') fields.push_back("");
    if (header.empty()) {
      header = fields;
      continue;
    }
    EXPECT_EQ(fields.size(), header.size()) << line;
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < header.size() && i < fields.size(); ++i) row[header[i]] = fields[i];
    rows.push_back(row);
  }
  return rows;
}

ReportOptions NoPlots() {
  ReportOptions o;
  o.plots = false;
  return o;
}

TEST(Report, CellsPairEachModeWithDcOverTheSameSeeds) {
  const fs::path dir = MakeSweep("report_cells", false);
  const ReportSummary s = WriteReport(dir, NoPlots());
  EXPECT_EQ(s.groups, 6);       // 2 delays × 3 modes
  EXPECT_EQ(s.comparisons, 4);  // sc and ac at each delay
  const auto cells = ReadCells(dir);
  ASSERT_EQ(cells.size(), 6u);
  for (const auto& c : cells) {
    const std::string mode = c.at("assistance.mode");
    const double delay = std::stod(c.at("uplink.delay_s"));
    int ok = 0;
    std::vector<double> a, b, d;
    int only_mode = 0, only_dc = 0, both_failed = 0;
    for (int seed = 1; seed <= kSeeds; ++seed) {
      ok += Succeeds(mode, seed);
      const bool sa = Succeeds(mode, seed), sb = Succeeds("dc", seed);
      only_mode += !sa && sb;
      only_dc += sa && !sb;
      both_failed += !sa && !sb;
      if (sa && sb) {
        a.push_back(Time(mode, seed, delay));
        b.push_back(Time("dc", seed, delay));
        d.push_back(a.back() - b.back());
      }
    }
    const stats::Proportion p = stats::Wilson(ok, kSeeds);
    EXPECT_EQ(std::stoi(c.at("successes")), ok) << mode;
    EXPECT_NEAR(std::stod(c.at("success_lo")), p.lo, 1e-15);
    EXPECT_NEAR(std::stod(c.at("success_hi")), p.hi, 1e-15);
    EXPECT_EQ(std::stoi(c.at("time_n")), ok);
    const double mean_lo = std::stod(c.at("time_mean_lo_s")), mean = std::stod(c.at("time_mean_s"));
    EXPECT_LT(mean_lo, mean);
    EXPECT_GT(std::stod(c.at("time_mean_hi_s")), mean);
    if (mode == "dc") {
      EXPECT_EQ(c.at("pairs"), "");
      EXPECT_EQ(c.at("time_ratio_to_dc"), "");
      continue;
    }
    EXPECT_EQ(std::stoi(c.at("pairs")), kSeeds);
    EXPECT_EQ(std::stoi(c.at("pairs_both_succeeded")), static_cast<int>(a.size()));
    EXPECT_EQ(std::stoi(c.at("pairs_only_mode_failed")), only_mode);
    EXPECT_EQ(std::stoi(c.at("pairs_only_dc_failed")), only_dc);
    EXPECT_EQ(std::stoi(c.at("pairs_both_failed")), both_failed);
    double sa = 0, sb = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      sa += a[i];
      sb += b[i];
    }
    const double ratio = std::stod(c.at("time_ratio_to_dc"));
    EXPECT_NEAR(ratio, sa / sb, 1e-12) << mode;
    EXPECT_LT(std::stod(c.at("time_ratio_lo")), ratio);
    EXPECT_GT(std::stod(c.at("time_ratio_hi")), ratio);
    const stats::WilcoxonResult w = stats::WilcoxonSignedRank(d);
    EXPECT_NEAR(std::stod(c.at("wilcoxon_p")), w.p_value, 1e-12) << mode;
    EXPECT_EQ(c.at("wilcoxon_exact"), "1");
  }
  // sc is faster than dc on every pair: the interval lies below 1 and the test rejects
  for (const auto& c : cells) {
    if (c.at("assistance.mode") != "sc") continue;
    EXPECT_LT(std::stod(c.at("time_ratio_hi")), 1.0);
    EXPECT_LT(std::stod(c.at("wilcoxon_p")), 0.01);
  }
  // summary.csv links each trial to its cell and its dc partner
  const std::string csv = core::ReadFile(dir / "summary.csv");
  EXPECT_NE(csv.find(",cell,dc_id,time_ratio_to_dc\n"), std::string::npos);
  EXPECT_NE(csv.find(",1,t0,0.8"), std::string::npos) << csv;  // sc seed 1 at 0.5 s: t12 vs t0
}

TEST(Report, SameSeedSameBytesOtherSeedOtherIntervals) {
  const fs::path dir = MakeSweep("report_bytes", false);
  WriteReport(dir, NoPlots());
  const std::string cells = core::ReadFile(dir / "cells.csv"),
                    md = core::ReadFile(dir / "summary.md"),
                    summary = core::ReadFile(dir / "summary.csv");
  WriteReport(dir, NoPlots());
  EXPECT_EQ(core::ReadFile(dir / "cells.csv"), cells);
  EXPECT_EQ(core::ReadFile(dir / "summary.md"), md);
  ReportOptions other = NoPlots();
  other.resampling_seed = 99;
  WriteReport(dir, other);
  EXPECT_NE(core::ReadFile(dir / "cells.csv"), cells);
  EXPECT_EQ(core::ReadFile(dir / "summary.csv"), summary);  // no resampling in the trial rows
  EXPECT_NE(core::ReadFile(dir / "summary.md").find("resampling seed 99"), std::string::npos);
}

TEST(Report, ReplicateKeysLeaveTheCellsAndJoinThePairs) {
  const fs::path dir = MakeSweep("report_operators", true);
  ReportOptions o = NoPlots();
  EXPECT_EQ(WriteReport(dir, o).groups, 12);  // the operator key is a condition by default
  o.replicate_keys = {"operator"};
  EXPECT_EQ(WriteReport(dir, o).groups, 6);
  for (const auto& c : ReadCells(dir)) {
    EXPECT_EQ(std::stoi(c.at("trials")), 2 * kSeeds);
    if (c.at("assistance.mode") != "dc") {
      EXPECT_EQ(std::stoi(c.at("pairs")), 2 * kSeeds);
    }
  }
  EXPECT_NE(core::ReadFile(dir / "summary.md").find("`operator`"), std::string::npos);
}

TEST(Report, ASuccessWithoutATimeIsBadData) {
  const fs::path dir = MakeSweep("report_bad", false);
  core::WriteFileAtomically(dir / "t3" / "metrics.json", R"({"complete": true, "success": true})");
  try {
    WriteReport(dir, NoPlots());
    FAIL() << "no error";
  } catch (const core::FileFormatError& e) {
    EXPECT_EQ(e.code(), core::ExitCode::kDataError);
    EXPECT_NE(std::string(e.what()).find("t3/metrics.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("completion_time_s"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace teleassist::sweep
