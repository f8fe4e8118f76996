// Sweep files: parsing, expansion into trial configs (cartesian grid, seeded random samples),
// content-hash IDs, shards and the sweep manifest.
#include "teleassist/sweep/sweep.hpp"

#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "teleassist/core/atomic_file.hpp"
#include "teleassist/core/config.hpp"
#include "teleassist/core/csv.hpp"
#include "teleassist/core/error.hpp"
#include "teleassist/core/hash.hpp"
#include "teleassist/experiments/trial.hpp"

namespace teleassist::sweep {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> Split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::string part;
  for (const char c : text) {
    if (c == separator) {
      parts.push_back(part);
      part.clear();
    } else {
      part += c;
    }
  }
  parts.push_back(part);
  return parts;
}

/// YAML text of a value: a scalar as written, anything else as flow YAML.
std::string ValueText(const YAML::Node& value) {
  if (value.IsScalar()) return value.Scalar();
  YAML::Emitter out;
  out << YAML::Flow << value;
  return out.c_str();
}

/// One axis of the expansion: the keys it sets and its values.
struct Axis {
  std::vector<std::string> keys;  ///< the '+'-separated keys of `name`
  std::string name;               ///< as written in the sweep file
  std::string place;              ///< line:column of the key in the sweep file
  std::vector<YAML::Node> values;
};

/// splitmix64: a portable, seeded stream for the random samples (std distributions differ
/// between standard libraries, this does not).
std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

/// Uniform in [0, 1) from (seed, sample, key): 53 random bits.
double Uniform01(std::uint64_t seed, std::uint64_t sample, std::uint64_t key) {
  const std::uint64_t h = SplitMix64(SplitMix64(SplitMix64(seed) ^ sample) ^ (key + 1));
  return static_cast<double>(h >> 11) * 0x1.0p-53;
}

std::string Join(const std::vector<KeyValue>& values) {
  std::string out;
  for (const KeyValue& kv : values) out += (out.empty() ? "" : ", ") + kv.key + "=" + kv.value;
  return out;
}

}  // namespace

std::string Fnv1a64(const std::string& text) { return core::Fnv1a64(text); }

std::string TrialId(const std::string& resolved_config, const fs::path& source_dir) {
  std::string canonical = resolved_config;
  std::string prefix = source_dir.lexically_normal().string();
  while (prefix.size() > 1 && prefix.back() == '/') prefix.pop_back();
  if (!prefix.empty() && prefix != "/") {
    std::string out;
    std::size_t at = 0;
    for (std::size_t hit; (hit = canonical.find(prefix, at)) != std::string::npos;) {
      out.append(canonical, at, hit - at).append("${source}");
      at = hit + prefix.size();
    }
    canonical = out.append(canonical, at, std::string::npos);
  }
  return Fnv1a64(canonical);
}

KeyValue ParseKeyValue(const std::string& text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw core::UsageError("'" + text + "' is not key=value (e.g. control.lqr_r=2)");
  }
  return {text.substr(0, eq), text.substr(eq + 1)};
}

Shard ParseShard(const std::string& text) {
  const std::size_t slash = text.find('/');
  Shard s;
  try {
    if (slash == std::string::npos) throw std::invalid_argument("no slash");
    std::size_t used = 0;
    s.index = std::stoi(text.substr(0, slash), &used);
    if (used != slash) throw std::invalid_argument("trailing");
    const std::string count = text.substr(slash + 1);
    s.count = std::stoi(count, &used);
    if (used != count.size()) throw std::invalid_argument("trailing");
  } catch (const std::exception&) {
    throw core::UsageError("--shard '" + text + "': expected I/N (e.g. 2/4)");
  }
  if (s.count < 1 || s.index < 1 || s.index > s.count) {
    throw core::UsageError("--shard '" + text + "': need 1 <= I <= N");
  }
  return s;
}

Sweep LoadSweep(const fs::path& file, const fs::path& source_dir,
                const std::vector<KeyValue>& extra) {
  const core::ConfigNode root = core::ConfigNode::LoadFile(file);  // 66 / 65 with line:col
  root.ExpectKeys({"name", "base", "set", "grid", "random"});
  const YAML::Node raw = YAML::LoadFile(file.string());
  const std::string where = file.string();

  Sweep sweep;
  sweep.file = file;
  sweep.name = root.GetString("name", file.stem().string());
  const fs::path folder = fs::absolute(file).parent_path();
  const fs::path base_rel = root.GetString("base");
  sweep.base = (base_rel.is_absolute() ? base_rel : folder / base_rel).lexically_normal();
  std::error_code ec;
  if (!fs::is_regular_file(sweep.base, ec)) {
    throw core::MissingInputError(sweep.base.string(),
                                  "no such trial config (the base of sweep " + where + ")");
  }
  core::ConfigNode::LoadFile(sweep.base);  // its own YAML errors, naming it
  const YAML::Node base_yaml = YAML::LoadFile(sweep.base.string());
  if (!base_yaml.IsMap()) {
    throw core::ConfigError(sweep.base.string(), "", "a trial config must be a map of keys");
  }

  // fixed settings: `set:` of the file, applied before the axes
  std::vector<std::pair<std::string, YAML::Node>> fixed;
  std::map<std::string, std::string> fixed_place;
  if (root.Has("set")) {
    const core::ConfigNode set = root.Child("set");
    if (!set.IsMap()) set.Fail("expected a map of trial-config keys to values");
    for (const std::string& key : set.Keys()) {
      fixed.emplace_back(key, raw["set"][key]);
      fixed_place[key] = set.Child(key).Place();
    }
  }

  std::vector<Axis> axes;
  std::set<std::string> seen;
  auto add_axis_keys = [&](Axis* axis, const core::ConfigNode& node) {
    axis->keys = Split(axis->name, '+');
    for (const std::string& k : axis->keys) {
      if (k.empty()) node.Fail("'" + axis->name + "': an empty key");
      if (!seen.insert(k).second) node.Fail("key '" + k + "' is swept twice");
    }
  };
  if (root.Has("grid")) {
    const core::ConfigNode grid = root.Child("grid");
    if (!grid.IsMap()) grid.Fail("expected a map of trial-config keys to lists of values");
    for (const std::string& key : grid.Keys()) {
      const core::ConfigNode values = grid.Child(key);
      Axis axis;
      axis.name = key;
      axis.place = values.Place();
      add_axis_keys(&axis, values);
      const std::vector<core::ConfigNode> elements = values.Elements();  // refuses a non-list
      if (elements.empty()) values.Fail("an empty list of values");
      const YAML::Node list = raw["grid"][key];
      for (std::size_t i = 0; i < list.size(); ++i) axis.values.push_back(list[i]);
      for (const std::string& k : axis.keys) sweep.keys.push_back(k);
      axes.push_back(std::move(axis));
    }
  }

  // random samples: one more axis whose values are whole samples (a map of key -> value)
  int samples = 0;
  std::vector<std::pair<std::string, std::pair<double, double>>> ranges;
  std::vector<std::string> range_place;
  std::uint64_t random_seed = 1;
  if (root.Has("random")) {
    const core::ConfigNode random = root.Child("random");
    random.ExpectKeys({"samples", "seed", "uniform"});
    samples = random.GetInt("samples");
    if (samples < 1) random.Child("samples").Fail("must be >= 1");
    const int seed = random.GetInt("seed", 1);
    if (seed < 0) random.Child("seed").Fail("must be >= 0");
    random_seed = static_cast<std::uint64_t>(seed);
    const core::ConfigNode uniform = random.Child("uniform");
    if (!uniform.IsMap()) uniform.Fail("expected a map of keys to [low, high]");
    for (const std::string& key : uniform.Keys()) {
      const core::ConfigNode range = uniform.Child(key);
      Axis probe;
      probe.name = key;
      add_axis_keys(&probe, range);
      const Eigen::VectorXd r = range.AsVector(2);
      if (!(r(0) <= r(1))) range.Fail("[low, high] needs low <= high");
      ranges.push_back({key, {r(0), r(1)}});
      range_place.push_back(range.Place());
      for (const std::string& k : probe.keys) {
        sweep.keys.push_back(k);
        sweep.random_keys.push_back(k);
      }
    }
  }

  // cartesian product: the last grid key varies fastest, random samples innermost
  std::size_t count = std::max(samples, 1);
  for (const Axis& a : axes) count *= a.values.size();
  if (axes.empty() && samples == 0) count = 1;  // no axes: the base config itself
  std::map<std::string, int> first_with_id;
  for (std::size_t n = 0; n < count; ++n) {
    YAML::Node config = YAML::Clone(base_yaml);
    SweepTrial trial;
    trial.index = static_cast<int>(n);
    auto set = [&](const std::string& key, const YAML::Node& value, const std::string& place) {
      const std::string problem = core::SetConfigKey(config, key, value);
      if (!problem.empty()) throw core::ConfigError(where, place, problem);
    };
    for (const auto& [key, value] : fixed) set(key, value, fixed_place[key]);

    std::size_t rest = n / static_cast<std::size_t>(std::max(samples, 1));
    const int sample = samples > 0 ? static_cast<int>(n % static_cast<std::size_t>(samples)) : -1;
    std::vector<std::size_t> pick(axes.size());
    for (std::size_t a = axes.size(); a-- > 0;) {
      pick[a] = rest % axes[a].values.size();
      rest /= axes[a].values.size();
    }
    std::vector<std::string> places;  // per varied entry, for messages
    for (std::size_t a = 0; a < axes.size(); ++a) {
      const YAML::Node& value = axes[a].values[pick[a]];
      for (const std::string& k : axes[a].keys) {
        set(k, value, axes[a].place);
        trial.varied.push_back({k, ValueText(value)});
        places.push_back(axes[a].place);
      }
    }
    for (std::size_t r = 0; r < ranges.size(); ++r) {
      const auto& [lo, hi] = ranges[r].second;
      const double v = lo + (hi - lo) * Uniform01(random_seed, static_cast<std::uint64_t>(sample),
                                                  static_cast<std::uint64_t>(r));
      const YAML::Node value(core::FormatNumber(v));
      for (const std::string& k : Split(ranges[r].first, '+')) {
        set(k, value, range_place[r]);
        trial.varied.push_back({k, core::FormatNumber(v)});
        places.push_back(range_place[r]);
      }
    }
    for (const KeyValue& kv : extra) {
      const YAML::Node value = YAML::Load(kv.value);
      for (const std::string& k : Split(kv.key, '+')) {
        const std::string problem = core::SetConfigKey(config, k, value);
        if (!problem.empty()) throw core::UsageError("--set " + kv.key + ": " + problem);
      }
    }
    config["name"] = sweep.name;

    YAML::Emitter emitter;
    emitter << config;
    experiments::TrialOptions options;
    try {
      options = experiments::ParseTrialConfig(
          core::ConfigNode::Parse(emitter.c_str(), sweep.base.string()), source_dir);
    } catch (const core::ConfigError& e) {
      // the place of the swept key the problem names, else the whole trial
      std::string place;
      std::size_t matched = 0;
      for (std::size_t v = 0; v < trial.varied.size(); ++v) {
        const std::string& key = trial.varied[v].key;
        if (key.size() > matched && e.problem().find(key) != std::string::npos) {
          place = places[v];
          matched = key.size();
        }
      }
      throw core::ConfigError(where, place,
                              "trial " + std::to_string(n) + " (" + Join(trial.varied) + ", base " +
                                  sweep.base.filename().string() + "): " + e.problem());
    }
    trial.config_yaml = experiments::ResolvedConfigYaml(options);
    trial.id = TrialId(trial.config_yaml, source_dir);
    const auto [it, fresh] = first_with_id.emplace(trial.id, trial.index);
    if (!fresh) {
      throw core::ConfigError(where, "",
                              "trials " + std::to_string(it->second) + " and " + std::to_string(n) +
                                  " resolve to the same trial config (ID " + trial.id + "; " +
                                  Join(trial.varied) +
                                  "): a swept value that changes nothing, or the same value twice");
    }
    sweep.trials.push_back(std::move(trial));
  }
  return sweep;
}

std::string ManifestJson(const Sweep& sweep) {
  nlohmann::ordered_json m;
  m["format"] = "teleassist-sweep/1";
  m["name"] = sweep.name;
  m["sweep_file"] = fs::absolute(sweep.file).lexically_normal().string();
  m["base"] = sweep.base.string();
  m["keys"] = sweep.keys;
  m["random_keys"] = sweep.random_keys;
  m["order"] =
      "cartesian product of grid keys in file order (last fastest), random samples innermost";
  nlohmann::ordered_json trials = nlohmann::ordered_json::array();
  for (const SweepTrial& t : sweep.trials) {
    nlohmann::ordered_json j;
    j["index"] = t.index;
    j["id"] = t.id;
    nlohmann::ordered_json varied = nlohmann::ordered_json::object();
    for (const KeyValue& kv : t.varied) varied[kv.key] = kv.value;
    j["varied"] = varied;
    j["config"] = "configs/" + t.id + ".yaml";
    trials.push_back(j);
  }
  m["trials"] = trials;
  return m.dump(2) + "\n";
}

Manifest ReadManifest(const fs::path& dir) {
  const fs::path file = dir / "sweep.json";
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) {
    throw core::MissingInputError(file.string(), "no sweep manifest (not a sweep output folder?)");
  }
  Manifest m;
  try {
    const nlohmann::json j = nlohmann::json::parse(core::ReadFile(file));
    m.name = j.at("name").get<std::string>();
    m.keys = j.at("keys").get<std::vector<std::string>>();
    m.random_keys = j.at("random_keys").get<std::vector<std::string>>();
    for (const nlohmann::json& t : j.at("trials")) {
      ManifestEntry e;
      e.index = t.at("index").get<int>();
      e.id = t.at("id").get<std::string>();
      for (const std::string& key : m.keys) {
        e.varied.push_back({key, t.at("varied").at(key).get<std::string>()});
      }
      m.trials.push_back(std::move(e));
    }
  } catch (const nlohmann::json::exception& e) {
    throw core::FileFormatError(file.string(), "",
                                std::string("not a sweep manifest: ") + e.what());
  }
  return m;
}

}  // namespace teleassist::sweep
