// `teleassist reproduce` (the quick plan of configs/reproduce.yaml, without videos) run end to end
// as a user runs it: demonstrations, learning, Tables I and II through the full simulation,
// tables, plots, README; a second run reuses every finished trial, writes the same tables and,
// with --check, judges the quick plan's claims of configs/claims.yaml (labels reproduce, claims).
#include <gtest/gtest.h>
#include <lodepng.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "teleassist/core/atomic_file.hpp"
#include "testing.hpp"

namespace teleassist::reproduce {
namespace {

namespace fs = std::filesystem;

testing::ShellResult Reproduce(const fs::path& out, const std::string& options = "") {
  return testing::RunShell(testing::ShellQuote(TELEASSIST_PROGRAM) + " reproduce --no-videos " +
                           options + " --out " + testing::ShellQuote(out.string()));
}

// Replaying a demonstration in its own configuration under direct control reproduces it: the
// remote end-effector tracks the recorded path to within the tracker's lag (a few mm; bound
// 1 cm², i.e. 1 cm RMS), the floor every other pair is measured against.
constexpr double kOwnReplayBound_cm2 = 1.0;
// The same for a real recording at the recordings' placement: its turn passes the edge of the
// arm's reach (the elbow nearly straight: docs/ARCHITECTURE.md, "Valve placement"), where the
// rigid grasp holds the hand up to 3 cm off the recorded path for about a second; bound 2 cm RMS.
constexpr double kOwnRealReplayBound_cm2 = 4.0;

std::vector<std::vector<std::string>> Rows(const fs::path& csv) {
  std::vector<std::vector<std::string>> rows;
  std::stringstream in(core::ReadFile(csv));
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream l(line);
    std::string cell;
    while (std::getline(l, cell, ',')) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

// How many distinct colours a PNG has (0 when it does not decode), and its size: a plot that
// gnuplot drew has axes, labels and lines in several colours; an empty or blank file has not.
int Colours(const fs::path& png, unsigned* w, unsigned* h) {
  std::vector<unsigned char> rgb;
  if (lodepng::decode(rgb, *w, *h, png.string(), LCT_RGB, 8) != 0) return 0;
  std::set<unsigned> colours;
  for (std::size_t i = 0; i + 2 < rgb.size(); i += 3) {
    colours.insert(rgb[i] << 16 | rgb[i + 1] << 8 | rgb[i + 2]);
  }
  return static_cast<int>(colours.size());
}

TEST(ReproduceCli, QuickPlanRunsEndToEndAndResumes) {
  const fs::path out = testing::MakeTempDir("reproduce_cli") / "quick";
  const testing::ShellResult first = Reproduce(out);
  ASSERT_EQ(first.code, 0) << first.out << first.err;
  for (const char* f :
       {"README.md", "table1.md", "table1.csv", "table1_pairs.csv", "table2.md", "table2.csv",
        "models.md", "plots/table1_valve.png", "plots/table2_target.png", "plots/paths_valve.png",
        "plots/model_valve.png", "plots/model_target.png", "demos/valve/demo_8.csv",
        "models/valve_testbed.json", "models/valve_testbed_phase.json"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  for (const char* plot : {"plots/table1_valve.png", "plots/table2_target.png",
                           "plots/paths_valve.png", "plots/model_valve.png"}) {
    unsigned w = 0, h = 0;
    EXPECT_GT(Colours(out / plot, &w, &h), 8) << plot << ": not a drawn plot";
    EXPECT_GE(w, 200u) << plot;
    EXPECT_GE(h, 150u) << plot;
  }
  // the README reports both tables and links the plots it has
  const std::string readme = core::ReadFile(out / "README.md");
  EXPECT_NE(readme.find("Table I"), std::string::npos);
  EXPECT_NE(readme.find("Table II"), std::string::npos);
  EXPECT_NE(readme.find("plots/"), std::string::npos);
  // every mode has a Table I row per set and a Table II row (header + rows)
  std::map<std::string, int> protocols;
  for (const std::vector<std::string>& row : Rows(out / "table1.csv")) ++protocols[row.front()];
  EXPECT_EQ(protocols["simulation"], 2 * 4 * 2);  // tasks × modes × {train, test}
  EXPECT_EQ(protocols["offline"], 2 * 4 * 2);
  // the valve's offline error per segment on the test set: (modes) × 4 segments
  std::map<std::string, int> segments;
  for (const std::vector<std::string>& row : Rows(out / "table1_segments.csv")) {
    ++segments[row.front()];
  }
  EXPECT_EQ(segments["offline"], 4 * 4);
  if (fs::exists(testing::ValveDataDir() / "frames.csv")) {
    // the real recordings: one task, the paper's product, its relevance weighting, and relevance
    // with the robot's base as a third frame
    EXPECT_EQ(protocols["offline_real"], 4 * 2 * 3);
    EXPECT_EQ(protocols["simulation_real"], 4 * 2);
    EXPECT_EQ(segments["offline_real"], (1 + 3 * 3) * 4);  // dc once, 3 models × 3 modes
  } else {
    EXPECT_EQ(protocols["offline_real"], 0);
    EXPECT_NE(core::ReadFile(out / "table1.md").find("were not found"), std::string::npos);
  }
  EXPECT_EQ(Rows(out / "table2.csv").size(), 1u + 2 * 2 * 4);  // tasks × families × modes
  // the own-configuration replays under direct control (task,model,mode,set,c,d,error_cm2,…)
  int own = 0, own_real = 0;
  for (const std::vector<std::string>& row : Rows(out / "table1_pairs.csv")) {
    if (row.size() < 7 || row[2] != "dc" || row[4] != row[5]) continue;
    const bool real = row[0] == "valve_real";
    ++(real ? own_real : own);
    EXPECT_LT(std::stod(row[6]), real ? kOwnRealReplayBound_cm2 : kOwnReplayBound_cm2)
        << row[0] << " configuration " << row[4];
  }
  EXPECT_EQ(own, 2) << "one own-configuration pair per task in the quick plan";
  EXPECT_EQ(own_real, fs::exists(testing::ValveDataDir() / "frames.csv") ? 1 : 0);
  // a second run finds every trial complete and writes the same tables; with --check it then
  // runs the claims' sweeps and judges every claim of configs/claims.yaml for the quick plan on
  // its interval (docs/RESULTS.md's statements): exit 3 and the failed claims when one fails
  const std::string table1 = core::ReadFile(out / "table1.csv");
  const std::string table2 = core::ReadFile(out / "table2.csv");
  const testing::ShellResult second = Reproduce(out, "--check");
  EXPECT_EQ(second.code, 0) << "a claim of docs/RESULTS.md failed:\n" << second.out << second.err;
  EXPECT_NE(second.out.find("(0 run now"), std::string::npos) << second.out;
  EXPECT_NE(second.out.find("claims (quick): "), std::string::npos) << second.out;
  EXPECT_EQ(second.out.find("FAIL "), std::string::npos) << second.out;
  EXPECT_TRUE(fs::exists(out / "claims.md"));
  EXPECT_EQ(core::ReadFile(out / "table1.csv"), table1);
  EXPECT_EQ(core::ReadFile(out / "table2.csv"), table2);
}

}  // namespace
}  // namespace teleassist::reproduce
