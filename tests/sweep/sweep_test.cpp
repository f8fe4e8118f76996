// Sweep files: expansion order, golden IDs stable across runs and checkouts, random samples, shard
// partition, and the errors a bad sweep file gets.
#include "teleassist/sweep/sweep.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <set>

#include "teleassist/core/atomic_file.hpp"
#include "teleassist/core/error.hpp"
#include "testing.hpp"

namespace teleassist::sweep {
namespace {

namespace fs = std::filesystem;

fs::path Data() { return teleassist::testing::SourceDir() / "tests/sweep/data"; }

std::string Value(const SweepTrial& t, const std::string& key) {
  for (const KeyValue& kv : t.varied) {
    if (kv.key == key) return kv.value;
  }
  return "<absent>";
}

/// A sweep file in a fresh folder beside a copy of the base config.
fs::path WriteSweep(const std::string& label, const std::string& text) {
  const fs::path dir = teleassist::testing::MakeTempDir(label);
  std::ofstream(dir / "sweep.yaml") << text;
  std::string base = core::ReadFile(Data() / "base_target.yaml");
  // the copy's model paths point into the source folder
  const std::string rel = "../../../models/";
  for (std::size_t at; (at = base.find(rel)) != std::string::npos;) {
    base.replace(at, rel.size(), (teleassist::testing::SourceDir() / "models").string() + "/");
  }
  std::ofstream(dir / "base.yaml") << base;
  return dir / "sweep.yaml";
}

/// The ConfigError message LoadSweep gives for `text`, or "" when it loads.
std::string ErrorOf(const std::string& text) {
  const fs::path file = WriteSweep("sweep_error", text);
  try {
    LoadSweep(file, teleassist::testing::SourceDir());
  } catch (const core::Error& e) {
    return std::to_string(static_cast<int>(e.code())) + " " + e.what();
  }
  return "";
}

TEST(SweepExpansion, CartesianOrderLastKeyFastestWithLinkedKeys) {
  const Sweep s = LoadSweep(Data() / "golden.yaml", teleassist::testing::SourceDir());
  EXPECT_EQ(s.name, "golden");
  EXPECT_EQ(s.keys, (std::vector<std::string>{"uplink.delay_s", "downlink.delay_s",
                                              "assistance.mode", "seed"}));
  ASSERT_EQ(s.trials.size(), 12u);  // 2 delays x 3 modes x 2 seeds
  const char* modes[] = {"dc", "sc", "ac"};
  for (int i = 0; i < 12; ++i) {
    const SweepTrial& t = s.trials[static_cast<std::size_t>(i)];
    EXPECT_EQ(t.index, i);
    EXPECT_EQ(Value(t, "uplink.delay_s"), i < 6 ? "0.25" : "0.5");
    EXPECT_EQ(Value(t, "downlink.delay_s"), Value(t, "uplink.delay_s"));
    EXPECT_EQ(Value(t, "assistance.mode"), modes[(i / 2) % 3]);
    EXPECT_EQ(Value(t, "seed"), i % 2 == 0 ? "1" : "2");
    // the resolved config carries the values, the fixed `set:` key and the sweep's name
    const std::string d = Value(t, "uplink.delay_s");
    EXPECT_NE(t.config_yaml.find("uplink:\n  delay_s: " + d), std::string::npos) << t.config_yaml;
    EXPECT_NE(t.config_yaml.find("downlink:\n  delay_s: " + d), std::string::npos);
    EXPECT_NE(t.config_yaml.find("linger_s: 0\n"), std::string::npos);
    EXPECT_NE(t.config_yaml.find("name: \"golden\""), std::string::npos);
    EXPECT_NE(t.config_yaml.find("seed: " + Value(t, "seed") + "\n"), std::string::npos);
    // model paths are absolute (resolved against the base config's folder)
    const fs::path model =
        (teleassist::testing::SourceDir() / "models/tp_hsmm/target.json").lexically_normal();
    EXPECT_NE(t.config_yaml.find("model: \"" + model.string() + "\""), std::string::npos)
        << t.config_yaml;
  }
}

TEST(SweepExpansion, GoldenIdsStableAcrossRunsAndCheckouts) {
  const Sweep a = LoadSweep(Data() / "golden.yaml", teleassist::testing::SourceDir());
  const Sweep b = LoadSweep(Data() / "golden.yaml", teleassist::testing::SourceDir());
  ASSERT_EQ(a.trials.size(), b.trials.size());
  std::set<std::string> ids;
  for (std::size_t i = 0; i < a.trials.size(); ++i) {
    EXPECT_EQ(a.trials[i].id, b.trials[i].id);
    EXPECT_EQ(a.trials[i].id, TrialId(a.trials[i].config_yaml, teleassist::testing::SourceDir()));
    EXPECT_EQ(a.trials[i].id.size(), 16u);
    ids.insert(a.trials[i].id);
  }
  EXPECT_EQ(ids.size(), a.trials.size());
  // Golden IDs: they change when the resolved config changes (a new trial-config key or default,
  // which is a different trial) -- then update this list from `teleassist sweep --dry-run`.
  const std::vector<std::string> golden = {
      "34e6209ebf4f9203", "3eea7c9b93ead62c", "de2472f3abf95430", "26bec712f6b05237",
      "d17954852466a9a6", "8c7d8dad49d29ca9", "15640732fa12758b", "e8ca8caa918d7bac",
      "c48071bb5a2ba5d8", "d09ed721f452f7b7", "0c3067cc5f9712ee", "365d9dbc47754229"};
  for (std::size_t i = 0; i < golden.size(); ++i) {
    EXPECT_EQ(a.trials[i].id, golden[i]) << "trial " << i;
  }
}

TEST(SweepIds, IndependentOfTheCheckoutFolder) {
  const std::string config = "scene:\n  stage: \"/home/a/teleassist/scenes/workcell.xml\"\n";
  const std::string moved = "scene:\n  stage: \"/srv/b/scenes/workcell.xml\"\n";
  EXPECT_EQ(TrialId(config, "/home/a/teleassist"), TrialId(moved, "/srv/b/"));
  EXPECT_NE(TrialId(config, "/home/a/teleassist"), TrialId(moved, "/home/a/teleassist"));
  EXPECT_EQ(Fnv1a64(""), "cbf29ce484222325");   // the FNV-1a 64 offset basis
  EXPECT_EQ(Fnv1a64("a"), "af63dc4c8601ec8c");  // published test vector
}

TEST(SweepExpansion, RandomSamplesAreSeededInRangeAndInnermost) {
  const Sweep a = LoadSweep(Data() / "random.yaml", teleassist::testing::SourceDir());
  const Sweep b = LoadSweep(Data() / "random.yaml", teleassist::testing::SourceDir());
  ASSERT_EQ(a.trials.size(), 6u);  // 2 modes x 3 samples
  EXPECT_EQ(a.random_keys,
            (std::vector<std::string>{"uplink.jitter_s", "operator.scripted.speed_m_s"}));
  std::set<std::string> jitters;
  for (std::size_t i = 0; i < a.trials.size(); ++i) {
    const SweepTrial& t = a.trials[i];
    EXPECT_EQ(t.id, b.trials[i].id);
    EXPECT_EQ(Value(t, "assistance.mode"), i < 3 ? "dc" : "sc");
    const double jitter = std::stod(Value(t, "uplink.jitter_s"));
    const double speed = std::stod(Value(t, "operator.scripted.speed_m_s"));
    EXPECT_GE(jitter, 0.0);
    EXPECT_LT(jitter, 0.05);
    EXPECT_GE(speed, 0.1);
    EXPECT_LT(speed, 0.2);
    // sample j is the same for both modes
    EXPECT_EQ(Value(t, "uplink.jitter_s"), Value(a.trials[i % 3], "uplink.jitter_s"));
    jitters.insert(Value(t, "uplink.jitter_s"));
  }
  EXPECT_EQ(jitters.size(), 3u);
}

TEST(SweepShards, PartitionCoversEveryTrialExactlyOnce) {
  for (int trials : {1, 5, 12, 13}) {
    for (int n = 1; n <= 5; ++n) {
      std::map<int, int> owners;
      for (int i = 1; i <= n; ++i) {
        const Shard shard = ParseShard(std::to_string(i) + "/" + std::to_string(n));
        for (int t = 0; t < trials; ++t) owners[t] += shard.Contains(t) ? 1 : 0;
      }
      for (int t = 0; t < trials; ++t) EXPECT_EQ(owners[t], 1) << t << " in " << n << " shards";
    }
  }
  EXPECT_THROW(ParseShard("0/2"), core::UsageError);
  EXPECT_THROW(ParseShard("3/2"), core::UsageError);
  EXPECT_THROW(ParseShard("1-2"), core::UsageError);
  EXPECT_THROW(ParseShard("1/2x"), core::UsageError);
}

TEST(SweepErrors, NameTheSweepFileTheKeyAndTheProblem) {
  // an unknown trial-config key: the trial config's own message, placed at the grid key
  std::string e = ErrorOf("base: base.yaml\ngrid:\n  uplink.delay: [1]\n");
  EXPECT_EQ(e.rfind("65 ", 0), 0u) << e;
  EXPECT_NE(e.find("sweep.yaml:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("uplink.delay=1"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key 'uplink.delay' (expected one of: delay_s,"), std::string::npos)
      << e;
  // a bad value
  e = ErrorOf("base: base.yaml\ngrid:\n  uplink.delay_s: [0.5, -1]\n");
  EXPECT_NE(e.find("sweep.yaml:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("trial 1 (uplink.delay_s=-1"), std::string::npos) << e;
  EXPECT_NE(e.find("uplink.delay_s"), std::string::npos) << e;
  e = ErrorOf("base: base.yaml\ngrid:\n  assistance.mode: [dc, xx]\n");
  EXPECT_NE(e.find("assistance.mode=xx"), std::string::npos) << e;
  // a value where a section is needed
  e = ErrorOf("base: base.yaml\ngrid:\n  seed.x: [1]\n");
  EXPECT_NE(e.find("'seed' is a value, not a section"), std::string::npos) << e;
  // structure of the sweep file itself
  e = ErrorOf("base: base.yaml\ngrid:\n  seed: []\n");
  EXPECT_NE(e.find("sweep.yaml:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("empty list"), std::string::npos) << e;
  e = ErrorOf("base: base.yaml\ngrid:\n  seed: 3\n");
  EXPECT_NE(e.find("grid.seed: expected a list"), std::string::npos) << e;
  e = ErrorOf("base: base.yaml\ngrids: {}\n");
  EXPECT_NE(e.find("unknown key 'grids'"), std::string::npos) << e;
  e = ErrorOf("base: base.yaml\ngrid:\n  seed: [1]\n  seed+uplink.delay_s: [2]\n");
  EXPECT_NE(e.find("'seed' is swept twice"), std::string::npos) << e;
  e = ErrorOf("base: base.yaml\ngrid:\n  seed: [1, 1]\n");
  EXPECT_NE(e.find("trials 0 and 1 resolve to the same trial config"), std::string::npos) << e;
  e = ErrorOf("base: base.yaml\nrandom: {samples: 2, uniform: {uplink.delay_s: [1, 0]}}\n");
  EXPECT_NE(e.find("low <= high"), std::string::npos) << e;
  // a missing base: exit 66 naming it and the sweep
  e = ErrorOf("base: nowhere.yaml\n");
  EXPECT_EQ(e.rfind("66 ", 0), 0u) << e;
  EXPECT_NE(e.find("nowhere.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("sweep.yaml"), std::string::npos) << e;
}

TEST(SweepExpansion, ExtraSettingsApplyToEveryTrialAndChangeTheIds) {
  const Sweep plain = LoadSweep(Data() / "golden.yaml", teleassist::testing::SourceDir());
  const Sweep set = LoadSweep(Data() / "golden.yaml", teleassist::testing::SourceDir(),
                              {ParseKeyValue("control.lqr_r=4")});
  ASSERT_EQ(plain.trials.size(), set.trials.size());
  for (std::size_t i = 0; i < set.trials.size(); ++i) {
    EXPECT_NE(set.trials[i].id, plain.trials[i].id);
    EXPECT_NE(set.trials[i].config_yaml.find("lqr_r: 4\n"), std::string::npos);
  }
  EXPECT_THROW(ParseKeyValue("control.lqr_r"), core::UsageError);
}

TEST(SweepPlanTest, CountsWithoutExpandingAndExpandsAnyTrialOnItsOwn) {
  // 10^5 trials: counted from the grid's shape, nothing expanded
  const fs::path file = WriteSweep("sweep_plan",
                                   "base: base.yaml\ngrid:\n"
                                   "  seed: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]\n"
                                   "  uplink.delay_s: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]\n"
                                   "  downlink.delay_s: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]\n"
                                   "  linger_s: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]\n"
                                   "  time_limit_s: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]\n");
  const SweepPlan plan = SweepPlan::Load(file, teleassist::testing::SourceDir());
  EXPECT_EQ(plan.size(), 100000u);
  // trial 54321: mixed-radix digits 5, 4, 3, 2, 1 of the five axes, the last fastest
  const SweepTrial t = plan.Expand(54321);
  EXPECT_EQ(t.index, 54321);
  EXPECT_EQ(Value(t, "seed"), "5");
  EXPECT_EQ(Value(t, "uplink.delay_s"), "4");
  EXPECT_EQ(Value(t, "downlink.delay_s"), "3");
  EXPECT_EQ(Value(t, "linger_s"), "2");
  EXPECT_EQ(Value(t, "time_limit_s"), "2");
  EXPECT_NE(t.config_yaml.find("\nseed: 5\n"), std::string::npos);
  EXPECT_EQ(t.id, plan.Expand(54321).id);
  // the streamed expansion is LoadSweep's, trial for trial
  const Sweep whole = LoadSweep(Data() / "random.yaml", teleassist::testing::SourceDir());
  const SweepPlan random =
      SweepPlan::Load(Data() / "random.yaml", teleassist::testing::SourceDir());
  std::vector<SweepTrial> streamed;
  ExpandSweep(random, [&](const SweepTrial& trial) { streamed.push_back(trial); });
  ASSERT_EQ(streamed.size(), whole.trials.size());
  for (std::size_t i = 0; i < streamed.size(); ++i) {
    EXPECT_EQ(streamed[i].id, whole.trials[i].id);
    EXPECT_EQ(streamed[i].config_yaml, whole.trials[i].config_yaml);
    EXPECT_EQ(random.Expand(i).id, whole.trials[i].id);
  }
}

TEST(SweepPlanTest, ASweepAboveTheLimitIsRefusedNamingItsCount) {
  std::string list = "[0, 1, 2, 3, 4, 5, 6, 7, 8, 9]";
  std::string grid = "base: base.yaml\ngrid:\n";
  for (const char* key : {"seed", "uplink.delay_s", "downlink.delay_s", "linger_s",
                          "uplink.jitter_s", "downlink.jitter_s", "control.lqr_r"}) {
    grid += std::string("  ") + key + ": " + list + "\n";
  }
  std::string e = ErrorOf(grid);  // 10^7
  EXPECT_EQ(e.rfind("65 ", 0), 0u) << e;
  EXPECT_NE(e.find("sweep.yaml:3:3: the sweep has 10000000 trials (10 x 10 x 10 x 10 x 10 x 10 x "
                   "10), above the limit of 100000 (max_trials"),
            std::string::npos)
      << e;
  e = ErrorOf("base: base.yaml\nrandom: {samples: 1000000000, uniform: {linger_s: [0, 1]}}\n");
  EXPECT_NE(e.find("the sweep has 1000000000 trials (1000000000 random samples), above the "
                   "limit of 100000"),
            std::string::npos)
      << e;
  // counts beyond 64 bits do not wrap
  std::string huge = "base: base.yaml\ngrid:\n";
  for (int k = 0; k < 25; ++k) huge += "  k" + std::to_string(k) + ": " + list + "\n";
  e = ErrorOf(huge);
  EXPECT_NE(e.find("the sweep has more than 1000000000 trials"), std::string::npos) << e;
  // the file's max_trials raises the limit, and is bounded itself
  const fs::path file =
      WriteSweep("sweep_limit",
                 "base: base.yaml\nmax_trials: 1000\ngrid:\n"
                 "  seed: " +
                     list + "\n  linger_s: " + list + "\n  uplink.delay_s: " + list + "\n");
  EXPECT_EQ(SweepPlan::Load(file, teleassist::testing::SourceDir()).size(), 1000u);
  EXPECT_THROW(SweepPlan::Load(file, teleassist::testing::SourceDir(), {}, 999), core::ConfigError);
  e = ErrorOf("base: base.yaml\nmax_trials: 0\n");
  EXPECT_NE(e.find("sweep.yaml:2:13: max_trials: must be 1..1000000000"), std::string::npos) << e;
}

TEST(SweepErrors, SetKeysAndBaseConfigErrorsArePlacedWhereTheyWereWritten) {
  // an unknown key in `set:`: placed at that key, and no empty value list in the message
  std::string e = ErrorOf("base: base.yaml\nset:\n  control.lqr: 4\n");
  EXPECT_NE(e.find("sweep.yaml:3:16: trial 0 (base base.yaml): unknown key 'control.lqr'"),
            std::string::npos)
      << e;
  e = ErrorOf("base: base.yaml\nset: {uplink.delay_s: -1}\ngrid:\n  seed: [1, 2]\n");
  EXPECT_NE(e.find("sweep.yaml:2:23: trial 0 (seed=1, base base.yaml): uplink.delay_s"),
            std::string::npos)
      << e;
  // an error in the base config: at the base's line:column, with the trial it showed in
  const fs::path file = WriteSweep("sweep_base_error", "base: base.yaml\ngrid:\n  seed: [1, 2]\n");
  std::string base = core::ReadFile(file.parent_path() / "base.yaml");
  base += "control: {lqr_r: -2}\n";
  core::WriteFileAtomically(file.parent_path() / "base.yaml", base);
  const int line = static_cast<int>(std::count(base.begin(), base.end(), '\n'));
  try {
    LoadSweep(file, teleassist::testing::SourceDir());
    ADD_FAILURE() << "expected an error";
  } catch (const core::ConfigError& error) {
    EXPECT_EQ(std::string(error.what()),
              (file.parent_path() / "base.yaml").string() + ":" + std::to_string(line) +
                  ":18: control.lqr_r: -2 must be > 0 (trial 0 of sweep " + file.string() +
                  ": seed=1)");
  }
  // a bad --set value is a usage error naming it
  try {
    LoadSweep(Data() / "golden.yaml", teleassist::testing::SourceDir(),
              {ParseKeyValue("control.lqr=4")});
    ADD_FAILURE() << "expected an error";
  } catch (const core::UsageError& error) {
    EXPECT_NE(std::string(error.what())
                  .find("--set control.lqr: trial 0: unknown key "
                        "'control.lqr'"),
              std::string::npos)
        << error.what();
  }
}

}  // namespace
}  // namespace teleassist::sweep
