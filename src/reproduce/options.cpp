// configs/reproduce.yaml → ReproduceOptions (reproduce.hpp).
#include <algorithm>
#include <set>

#include "teleassist/assist/registry.hpp"
#include "teleassist/core/config.hpp"
#include "teleassist/core/error.hpp"
#include "teleassist/reproduce/reproduce.hpp"

namespace teleassist::reproduce {
namespace {

namespace fs = std::filesystem;

fs::path Resolve(const fs::path& base, const std::string& path) {
  const fs::path p(path);
  return p.is_absolute() ? p : (base / p).lexically_normal();
}

std::vector<int> ConfigurationList(const core::ConfigNode& node) {
  std::vector<int> out;
  for (const core::ConfigNode& e : node.Elements()) {
    const int i = e.AsInt();
    if (i < 1) e.Fail("configuration numbers start at 1");
    if (std::find(out.begin(), out.end(), i) != out.end()) e.Fail("listed twice");
    out.push_back(i);
  }
  if (out.empty()) node.Fail("empty list");
  return out;
}

ModelVariant ParseVariant(const core::ConfigNode& node) {
  node.ExpectKeys({"name", "states", "frames", "frame_weighting"});
  ModelVariant v;
  v.name = node.GetString("name");
  if (v.name.empty() || v.name.find_first_of("/ ") != std::string::npos)
    node.Child("name").Fail("a model name must be non-empty, without '/' or spaces");
  v.states = node.GetInt("states");
  if (v.states < 1) node.Child("states").Fail("must be >= 1");
  if (node.Has("frames")) {
    for (const core::ConfigNode& e : node.Child("frames").Elements()) {
      const std::string name = e.AsString();
      if (std::find(v.frames.begin(), v.frames.end(), name) != v.frames.end())
        e.Fail("frame '" + name + "' is listed twice");
      v.frames.push_back(name);
    }
    if (v.frames.empty()) node.Child("frames").Fail("lists no frame (leave it out for all)");
  }
  const std::string w = node.GetString("frame_weighting", "relevance");
  if (w == "product") {
    v.weighting = hsmm::FrameWeighting::kProduct;
  } else if (w != "relevance") {
    node.Child("frame_weighting").Fail("expected product or relevance, got '" + w + "'");
  }
  return v;
}

TaskPlan ParseTask(const core::ConfigNode& node, const fs::path& base) {
  node.ExpectKeys({"name", "demos", "train", "test", "trial_configs", "models"});
  TaskPlan t;
  t.name = node.GetString("name");
  const std::optional<teleop::TaskKind> kind = teleop::ParseTask(t.name);
  if (!kind) node.Child("name").Fail("unknown task '" + t.name + "' (expected target or valve)");
  t.task = *kind;
  t.demos_config = Resolve(base, node.GetString("demos"));
  if (!fs::exists(t.demos_config))
    node.Child("demos").Fail("no such file: " + t.demos_config.string());
  t.train = ConfigurationList(node.Child("train"));
  t.test = ConfigurationList(node.Child("test"));
  for (int i : t.test) {
    if (std::find(t.train.begin(), t.train.end(), i) != t.train.end())
      node.Child("test").Fail("configuration " + std::to_string(i) + " is also in train");
  }
  t.trial_configs = Resolve(base, node.GetString("trial_configs", "."));
  for (const core::ConfigNode& m : node.Child("models").Elements())
    t.models.push_back(ParseVariant(m));
  if (t.models.empty()) node.Child("models").Fail("no model variant given");
  return t;
}

void ParseModes(const core::ConfigNode& node, ReproduceOptions* o) {
  for (const core::ConfigNode& e : node.Elements()) {
    const std::string mode = e.AsString();
    if (assist::FindPolicy(mode) < 0) e.Fail("unknown assistance mode '" + mode + "'");
    o->modes.push_back(mode);
  }
  if (o->modes.empty() || o->modes.front() != "dc")
    node.Fail("the modes must start with dc (the tables' ratios are to direct control)");
}

void ParseQuick(const core::ConfigNode& node, ReproduceOptions* o) {
  node.ExpectKeys({"models", "table1_demonstrations", "table2_repeats", "table2_population"});
  if (node.Has("models")) {
    for (const core::ConfigNode& e : node.Child("models").Elements())
      o->quick_models.push_back(e.AsString());
  }
  o->quick_table1_demos = node.GetInt("table1_demonstrations", o->quick_table1_demos);
  if (o->quick_table1_demos < 1) node.Child("table1_demonstrations").Fail("must be >= 1");
  o->quick_table2_repeats = node.GetInt("table2_repeats", o->quick_table2_repeats);
  if (o->quick_table2_repeats < 1) node.Child("table2_repeats").Fail("must be >= 1");
  o->quick_table2_population = node.GetInt("table2_population", o->quick_table2_population);
  if (o->quick_table2_population < 1) node.Child("table2_population").Fail("must be >= 1");
}

// table2.population (an operator.population section without member and family) and families
void ParseTable2Operators(const core::ConfigNode& t2, Table2Options* o) {
  if (t2.Has("population")) {
    const core::ConfigNode p = t2.Child("population");
    if (p.Has("member")) p.Child("member").Fail("Table II runs every member: leave member out");
    if (p.Has("family")) p.Child("family").Fail("Table II's families are table2.families");
    o->population = operators::ParsePopulationOptions(p);
  }
  if (!t2.Has("families")) return;
  o->families.clear();
  for (const core::ConfigNode& e : t2.Child("families").Elements()) {
    const std::string name = e.AsString();
    if (name == "accepting") {
      o->families.push_back(operators::Family::kAccepting);
    } else if (name == "insisting") {
      o->families.push_back(operators::Family::kInsisting);
    } else {
      e.Fail("unknown family '" + name + "' (expected one of: accepting, insisting)");
    }
    for (std::size_t i = 0; i + 1 < o->families.size(); ++i) {
      if (o->families[i] == o->families.back()) e.Fail("listed twice");
    }
  }
  if (o->families.empty()) t2.Child("families").Fail("no family given");
}

// the quick plan: the listed variants only, each must exist in every task
void Narrow(const core::ConfigNode& root, ReproduceOptions* o) {
  if (o->quick_models.empty()) return;
  for (TaskPlan& t : o->tasks) {
    std::vector<ModelVariant> kept;
    for (const ModelVariant& v : t.models) {
      if (std::find(o->quick_models.begin(), o->quick_models.end(), v.name) !=
          o->quick_models.end())
        kept.push_back(v);
    }
    if (kept.empty()) {
      root.Child("quick").Child("models").Fail("task " + t.name +
                                               " has none of these model variants");
    }
    t.models = kept;
  }
  o->table2.repeats = std::min(o->table2.repeats, o->quick_table2_repeats);
  o->table2.population.size = std::min(o->table2.population.size, o->quick_table2_population);
}

}  // namespace

ReproduceOptions LoadReproduceOptions(const fs::path& file, bool quick) {
  if (!fs::exists(file)) throw core::MissingInputError(file.string(), "no such file");
  const core::ConfigNode root = core::ConfigNode::LoadFile(file);
  root.ExpectKeys({"modes", "tasks", "table2", "video", "quick", "real_valve_data"});
  const fs::path base = fs::absolute(file).parent_path();
  ReproduceOptions o;
  o.file = file;
  ParseModes(root.Child("modes"), &o);
  std::set<std::string> names;
  for (const core::ConfigNode& t : root.Child("tasks").Elements()) {
    o.tasks.push_back(ParseTask(t, base));
    if (!names.insert(o.tasks.back().name).second) t.Child("name").Fail("task listed twice");
  }
  if (o.tasks.empty()) root.Child("tasks").Fail("no task given");
  if (root.Has("table2")) {
    const core::ConfigNode t2 = root.Child("table2");
    t2.ExpectKeys({"repeats", "delay_s", "time_limit_s", "population", "families"});
    o.table2.repeats = t2.GetInt("repeats", o.table2.repeats);
    if (o.table2.repeats < 1) t2.Child("repeats").Fail("must be >= 1");
    o.table2.delay_s = t2.GetDouble("delay_s", o.table2.delay_s);
    if (!(o.table2.delay_s >= 0)) t2.Child("delay_s").Fail("must be >= 0");
    o.table2.time_limit_s = t2.GetDouble("time_limit_s", o.table2.time_limit_s);
    if (!(o.table2.time_limit_s > 0)) t2.Child("time_limit_s").Fail("must be > 0");
    ParseTable2Operators(t2, &o.table2);
  }
  if (root.Has("video")) {
    const core::ConfigNode v = root.Child("video");
    v.ExpectKeys({"enabled", "width", "height"});
    o.videos = v.GetBool("enabled", o.videos);
    o.video_width = v.GetInt("width", o.video_width);
    o.video_height = v.GetInt("height", o.video_height);
    if (o.video_width < 2 || o.video_width % 2 || o.video_height < 2 || o.video_height % 2)
      v.Fail("width and height must be even and >= 2 (yuv420p video)");
  }
  if (root.Has("real_valve_data")) {
    const core::ConfigNode real = root.Child("real_valve_data");
    real.ExpectKeys({"folder", "states", "trial_config"});
    o.real_valve_data = Resolve(base, real.GetString("folder"));
    o.real_valve_states = real.GetInt("states", o.real_valve_states);
    if (o.real_valve_states < 1) real.Child("states").Fail("must be >= 1");
    if (real.Has("trial_config")) {
      o.real_valve_trial_config = Resolve(base, real.GetString("trial_config"));
      if (!fs::exists(o.real_valve_trial_config))
        real.Child("trial_config").Fail("no such file: " + o.real_valve_trial_config.string());
    }
  }
  if (root.Has("quick")) ParseQuick(root.Child("quick"), &o);
  if (quick) Narrow(root, &o);
  return o;
}

}  // namespace teleassist::reproduce
