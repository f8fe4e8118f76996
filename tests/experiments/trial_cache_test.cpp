// A sweep worker's cache (trial_cache.hpp): the scene key follows every composition input, trials
// run through the cache compile once and give the files a trial without it gives, and a model
// file or recording rewritten between trials is read again.
#include "teleassist/experiments/trial_cache.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "teleassist/core/atomic_file.hpp"
#include "teleassist/core/config.hpp"
#include "teleassist/experiments/trial.hpp"
#include "testing.hpp"

namespace teleassist::experiments {
namespace {

namespace fs = std::filesystem;

TrialOptions Config(const std::string& yaml) {
  TrialOptions o = ParseTrialConfig(
      core::ConfigNode::Parse(yaml, (testing::SourceDir() / "configs" / "t.yaml").string()),
      testing::SourceDir());
  o.quiet = true;
  return o;
}

constexpr const char* kTarget =
    "task: {kind: target}\ntime_limit_s: 0.6\nuplink: {delay_s: 0.1}\ndownlink: {delay_s: 0.1}\n"
    "assistance:\n  models: [{task: target, model: ../models/tp_hsmm/target.json,"
    " phase_model: ../models/tp_hsmm/target_phase.json}]\n";

std::map<std::string, std::string> Files(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    files[e.path().filename().string()] = core::ReadFile(e.path());
  }
  return files;
}

TEST(SceneKey, ChangesWithEveryCompositionInput) {
  const robot::ComposeOptions base = robot::ComposeOptions::Defaults(testing::SourceDir());
  const std::string key = SceneKey(base);
  EXPECT_EQ(key.size(), 16u);
  EXPECT_EQ(SceneKey(robot::ComposeOptions::Defaults(testing::SourceDir())), key);
  const fs::path dir = testing::MakeTempDir("scene_key");
  core::WriteFileAtomically(dir / "stage.xml", core::ReadFile(base.stage) + "<!-- edited -->\n");
  const std::vector<std::pair<const char*, std::function<void(robot::ComposeOptions*)>>> changes = {
      {"stage content", [&](robot::ComposeOptions* c) { c->stage = dir / "stage.xml"; }},
      {"tool", [](robot::ComposeOptions* c) { c->tool_mjcf.clear(); }},
      {"valve position",
       [](robot::ComposeOptions* c) {
         c->workcell.valve_position = Eigen::Vector3d(0.5, -1, 0.2);
       }},
      {"valve orientation",
       [](robot::ComposeOptions* c) {
         c->workcell.valve_orientation = Eigen::Vector4d(0, 1, 0, 0);
       }},
      {"valve angle", [](robot::ComposeOptions* c) { c->workcell.valve_angle = 0.5; }},
      {"target position",
       [](robot::ComposeOptions* c) {
         c->workcell.target_position = Eigen::Vector3d(0.5, -0.5, 0.1);
       }},
      {"target orientation",
       [](robot::ComposeOptions* c) {
         c->workcell.target_orientation = Eigen::Vector4d(0, 0, 1, 0);
       }},
      {"arm prefix", [](robot::ComposeOptions* c) { c->arms[0].prefix = "left_"; }},
      {"arm mount", [](robot::ComposeOptions* c) { c->arms[1].mount_frame = "left_arm_mount"; }},
      {"arm tool",
       [](robot::ComposeOptions* c) { c->arms[0].carries_tool = !c->arms[0].carries_tool; }},
      {"armature", [](robot::ComposeOptions* c) { c->armature = 0.02; }},
      {"exclude distance", [](robot::ComposeOptions* c) { c->exclude_joint_distance = 1; }},
      {"collide from", [](robot::ComposeOptions* c) { c->collide_from_joint = 3; }},
      {"obstacles", [](robot::ComposeOptions* c) { c->obstacle_geoms.clear(); }},
      {"arm contacts", [](robot::ComposeOptions* c) { c->arm_contacts = true; }},
      {"all contacts", [](robot::ComposeOptions* c) { c->all_contacts = true; }},
      {"grasp offset", [](robot::ComposeOptions* c) { c->grasp_offset = 0.1; }},
      {"torso body", [](robot::ComposeOptions* c) { c->torso_body = "base"; }},
      {"grasp prefix", [](robot::ComposeOptions* c) { c->grasp_prefix = "master_"; }},
      {"grasp body", [](robot::ComposeOptions* c) { c->grasp_body.clear(); }},
      {"grasp weld", [](robot::ComposeOptions* c) { c->grasp_weld = "weld"; }},
      {"tool tip site", [](robot::ComposeOptions* c) { c->tool_tip_site = "tip"; }},
  };
  for (const auto& [what, change] : changes) {
    robot::ComposeOptions c = base;
    change(&c);
    EXPECT_NE(SceneKey(c), key) << what;
  }
}

TEST(TrialCache, TrialsThroughTheCacheCompileOnceAndMatchTrialsWithout) {
  const fs::path dir = testing::MakeTempDir("trial_cache");
  TrialCache cache;
  for (const char* mode : {"dc", "sc", "ac"}) {
    TrialOptions o = Config(std::string(kTarget));
    o.assistance.mode = mode;
    RunTrial(o, dir / (std::string(mode) + "_cached"), cache);
    RunTrial(o, dir / (std::string(mode) + "_alone"));
    EXPECT_EQ(Files(dir / (std::string(mode) + "_cached")),
              Files(dir / (std::string(mode) + "_alone")))
        << mode;
  }
  EXPECT_EQ(cache.counts().compilations, 1);
  EXPECT_EQ(cache.counts().scene_misses, 1);
  EXPECT_EQ(cache.counts().scene_hits, 2);
  EXPECT_EQ(cache.counts().model_misses, 2);  // target.json and target_phase.json
  EXPECT_EQ(cache.counts().model_hits, 4);
  // another valve angle is another scene
  TrialOptions valve = Config("task: {kind: valve, valve_angle_deg: 60}\ntime_limit_s: 0.2\n");
  RunTrial(valve, dir / "valve", cache);
  EXPECT_EQ(cache.counts().compilations, 2);
}

TEST(TrialCache, FilesRewrittenBetweenTrialsAreReadAgainAndTheCacheStaysBounded) {
  const fs::path dir = testing::MakeTempDir("trial_cache_files");
  const fs::path model = testing::SourceDir() / "models" / "tp_hsmm" / "target.json";
  const std::string text = core::ReadFile(model);
  core::WriteFileAtomically(dir / "m.json", text);
  TrialCache cache(/*scene_capacity=*/2, /*file_capacity=*/2);
  const auto first = cache.Model(dir / "m.json");
  EXPECT_EQ(cache.Model(dir / "m.json"), first);  // the same content: the same model
  core::WriteFileAtomically(dir / "m.json", text + "\n");
  const auto second = cache.Model(dir / "m.json");
  EXPECT_NE(second, first);
  EXPECT_EQ(cache.counts().model_misses, 2);
  EXPECT_EQ(cache.counts().model_hits, 1);
  // a third path pushes the least recently used out: asked for again, it is read again
  core::WriteFileAtomically(dir / "a.json", text);
  core::WriteFileAtomically(dir / "b.json", text);
  cache.Model(dir / "a.json");
  cache.Model(dir / "b.json");
  cache.Model(dir / "m.json");
  EXPECT_EQ(cache.counts().model_misses, 5);
  // scenes: at most two kept, a running trial keeps its own
  robot::ComposeOptions c = robot::ComposeOptions::Defaults(testing::SourceDir());
  const std::shared_ptr<CachedScene> kept = cache.Compose(c);
  for (double angle : {0.1, 0.2, 0.3}) {
    c.workcell.valve_angle = angle;
    cache.Compose(c);
  }
  EXPECT_EQ(kept.use_count(), 1);  // evicted from the cache, alive through this reference
  EXPECT_FALSE(kept->mjcf.empty());
}

}  // namespace
}  // namespace teleassist::experiments
