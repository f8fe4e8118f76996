// Sweep files read and checked (SweepPlan::Load) and expanded one trial at a time
// (SweepPlan::Expand): the cartesian grid by mixed-radix digits of the index, seeded random
// samples from a counter-based stream, so trial n costs the same whatever the sweep's size.
#include <yaml-cpp/yaml.h>

#include <limits>
#include <set>

#include "teleassist/core/atomic_file.hpp"
#include "teleassist/core/config.hpp"
#include "teleassist/core/csv.hpp"
#include "teleassist/core/error.hpp"
#include "teleassist/experiments/trial.hpp"
#include "teleassist/sweep/sweep.hpp"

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
  for (const KeyValue& kv : values) {
    out += (out.empty() ? "" : ", ") + kv.key + "=" + core::EchoValue(kv.value);
  }
  return out;
}

/// One axis of the grid: the keys it sets and its values.
struct Axis {
  std::vector<std::string> keys;  ///< the '+'-separated keys of `name`
  std::string place;              ///< line:column of the values in the sweep file
  std::vector<YAML::Node> values;
};

/// One uniform range of the random samples.
struct Range {
  std::vector<std::string> keys;
  double lo = 0.0, hi = 0.0;
  std::string place;
};

/// A setting the sweep applies to every trial: `set:` of the file or `--set` (extra).
struct Fixed {
  std::string key;
  YAML::Node value;
  std::string place;  ///< in the sweep file; empty for `--set`
};

/// `a * b`, or the ceiling + 1 when it is larger (the count is then refused anyway).
std::uint64_t CappedProduct(std::uint64_t a, std::uint64_t b) {
  const std::uint64_t over = kMaxTrialsCeiling + 1;
  if (a == 0 || b == 0) return 0;
  return a > over / b ? over : std::min(a * b, over);
}

}  // namespace

struct SweepPlan::Impl {
  fs::path file, base, source_dir;
  std::string where, name;
  std::string base_text;  ///< the base config as read
  YAML::Node base_yaml;   ///< and as parsed and checked
  std::vector<std::string> keys, random_keys;
  std::vector<Fixed> fixed, extra;
  std::vector<Axis> axes;
  std::vector<Range> ranges;
  std::uint64_t samples = 0, random_seed = 1, count = 1;

  void ReadGrid(const core::ConfigNode& root, std::set<std::string>* seen);
  void ReadRandom(const core::ConfigNode& root, std::set<std::string>* seen);
  void Count(const core::ConfigNode& root, std::uint64_t max_trials);
  /// Trial `index`; `marked`: the base with the line:column of its nodes (for an error's place).
  SweepTrial Expand(std::uint64_t index, bool marked) const;
  [[noreturn]] void Relocate(const core::ConfigError& e, const SweepTrial& trial,
                             const std::vector<std::pair<std::string, std::string>>& set) const;
};

namespace {

/// The '+'-separated keys of an axis name, each swept once.
std::vector<std::string> AxisKeys(const std::string& name, const core::ConfigNode& node,
                                  std::set<std::string>* seen) {
  std::vector<std::string> keys = Split(name, '+');
  for (const std::string& k : keys) {
    if (k.empty()) node.Fail("'" + name + "': an empty key");
    if (!seen->insert(k).second) node.Fail("key '" + k + "' is swept twice");
  }
  return keys;
}

}  // namespace

void SweepPlan::Impl::ReadGrid(const core::ConfigNode& root, std::set<std::string>* seen) {
  if (!root.Has("grid")) return;
  const core::ConfigNode grid = root.Child("grid");
  if (!grid.IsMap()) grid.Fail("expected a map of trial-config keys to lists of values");
  for (const std::string& key : grid.Keys()) {
    const core::ConfigNode values = grid.Child(key);
    Axis axis;
    axis.place = values.Place();
    axis.keys = AxisKeys(key, values, seen);
    const std::vector<core::ConfigNode> elements = values.Elements();  // refuses a non-list
    if (elements.empty()) values.Fail("an empty list of values");
    for (const core::ConfigNode& e : elements) axis.values.push_back(e.yaml());
    for (const std::string& k : axis.keys) keys.push_back(k);
    axes.push_back(std::move(axis));
  }
}

void SweepPlan::Impl::ReadRandom(const core::ConfigNode& root, std::set<std::string>* seen) {
  if (!root.Has("random")) return;
  const core::ConfigNode random = root.Child("random");
  random.ExpectKeys({"samples", "seed", "uniform"});
  const int n = random.GetInt("samples");
  if (n < 1) random.Child("samples").Fail("must be >= 1");
  samples = static_cast<std::uint64_t>(n);
  random_seed = random.Has("seed") ? random.Child("seed").AsUint64() : 1;
  const core::ConfigNode uniform = random.Child("uniform");
  if (!uniform.IsMap()) uniform.Fail("expected a map of keys to [low, high]");
  for (const std::string& key : uniform.Keys()) {
    const core::ConfigNode node = uniform.Child(key);
    Range range;
    range.keys = AxisKeys(key, node, seen);
    const Eigen::VectorXd r = node.AsVector(2);
    if (!(r(0) <= r(1))) node.Fail("[low, high] needs low <= high");
    range.lo = r(0);
    range.hi = r(1);
    range.place = node.Place();
    for (const std::string& k : range.keys) {
      keys.push_back(k);
      random_keys.push_back(k);
    }
    ranges.push_back(std::move(range));
  }
}

void SweepPlan::Impl::Count(const core::ConfigNode& root, std::uint64_t max_trials) {
  // cartesian product: the last grid key varies fastest, random samples innermost
  std::string shape;
  for (const Axis& a : axes) {
    count = CappedProduct(count, a.values.size());
    shape += (shape.empty() ? "" : " x ") + std::to_string(a.values.size());
  }
  if (samples > 0) {
    count = CappedProduct(count, samples);
    shape += (shape.empty() ? "" : " x ") + std::to_string(samples) + " random samples";
  }
  std::uint64_t limit = kDefaultMaxTrials;
  if (root.Has("max_trials")) {
    limit = root.Child("max_trials").AsUint64();
    if (limit < 1 || limit > kMaxTrialsCeiling) {
      root.Child("max_trials").Fail("must be 1.." + std::to_string(kMaxTrialsCeiling));
    }
  }
  if (max_trials > 0) limit = max_trials;
  if (count <= limit) return;
  const std::string place = root.Has("grid")     ? root.Child("grid").Place()
                            : root.Has("random") ? root.Child("random").Place()
                                                 : root.Place();
  const std::string n = count > kMaxTrialsCeiling ? "more than " + std::to_string(kMaxTrialsCeiling)
                                                  : std::to_string(count);
  throw core::ConfigError(where, place,
                          "the sweep has " + n + " trials (" + shape + "), above the limit of " +
                              std::to_string(limit) +
                              " (max_trials in the sweep file or --max-trials raise it, up to " +
                              std::to_string(kMaxTrialsCeiling) + ")");
}

SweepPlan SweepPlan::Load(const fs::path& file, const fs::path& source_dir,
                          const std::vector<KeyValue>& extra, std::uint64_t max_trials) {
  if (max_trials > kMaxTrialsCeiling) {
    throw core::UsageError("--max-trials " + std::to_string(max_trials) + ": at most " +
                           std::to_string(kMaxTrialsCeiling));
  }
  const core::ConfigNode root = core::ConfigNode::LoadFile(file);  // 66 / 65 with line:col
  root.ExpectKeys({"name", "base", "set", "grid", "random", "max_trials"});
  auto p = std::make_shared<Impl>();
  p->file = file;
  p->where = file.string();
  p->source_dir = source_dir;
  p->name = root.GetString("name", file.stem().string());
  const fs::path folder = fs::absolute(file).parent_path();
  const fs::path base_rel = root.GetString("base");
  p->base = (base_rel.is_absolute() ? base_rel : folder / base_rel).lexically_normal();
  std::error_code ec;
  if (!fs::is_regular_file(p->base, ec)) {
    throw core::MissingInputError(p->base.string(),
                                  "no such trial config (the base of sweep " + p->where + ")");
  }
  p->base_text = core::ReadFile(p->base);
  const core::ConfigNode base = core::ConfigNode::Parse(p->base_text, p->base.string());
  if (!base.IsMap()) base.Fail("a trial config must be a map of keys");
  p->base_yaml = base.yaml();

  // fixed settings: `set:` of the file, applied before the axes
  if (root.Has("set")) {
    const core::ConfigNode set = root.Child("set");
    if (!set.IsMap()) set.Fail("expected a map of trial-config keys to values");
    for (const std::string& key : set.Keys()) {
      p->fixed.push_back({key, set.Child(key).yaml(), set.Child(key).Place()});
    }
  }
  std::set<std::string> seen;
  p->ReadGrid(root, &seen);
  p->ReadRandom(root, &seen);
  for (const KeyValue& kv : extra) {
    try {
      p->extra.push_back({kv.key, core::ConfigNode::Parse(kv.value, "--set").yaml(), ""});
    } catch (const core::ConfigError& e) {
      throw core::UsageError("--set " + kv.key + ": " + e.problem());
    }
  }
  p->Count(root, max_trials);
  SweepPlan plan;
  plan.impl_ = std::move(p);
  return plan;
}

std::uint64_t SweepPlan::size() const { return impl_->count; }
const fs::path& SweepPlan::file() const { return impl_->file; }
const fs::path& SweepPlan::base() const { return impl_->base; }
const std::string& SweepPlan::name() const { return impl_->name; }
const std::vector<std::string>& SweepPlan::keys() const { return impl_->keys; }
const std::vector<std::string>& SweepPlan::random_keys() const { return impl_->random_keys; }

SweepTrial SweepPlan::Expand(std::uint64_t index) const {
  TELEASSIST_CHECK(index < impl_->count, "SweepPlan::Expand(): index out of range");
  return impl_->Expand(index, false);
}

SweepTrial SweepPlan::Impl::Expand(std::uint64_t index, bool marked) const {
  const Impl& p = *this;
  // the base: a deep copy (YAML::Clone, fast, loses the line:column of every node), or parsed
  // afresh to place an error found on the copy
  YAML::Node config = marked ? YAML::Load(p.base_text) : YAML::Clone(p.base_yaml);
  SweepTrial trial;
  trial.index = static_cast<int>(index);
  std::vector<std::pair<std::string, std::string>> set;  // every key set: key, place
  auto apply = [&](const std::string& key, const YAML::Node& value, const std::string& place) {
    const std::string problem = core::SetConfigKey(config, key, value);
    if (!problem.empty()) {
      if (place.empty()) throw core::UsageError("--set " + key + ": " + problem);
      throw core::ConfigError(p.where, place, problem);
    }
    set.emplace_back(key, place);
  };
  for (const Fixed& f : p.fixed) apply(f.key, f.value, f.place);

  // the grid position: mixed-radix digits of index / samples, the last axis fastest
  std::uint64_t rest = index / std::max<std::uint64_t>(p.samples, 1);
  const std::uint64_t sample = p.samples > 0 ? index % p.samples : 0;
  std::vector<std::size_t> pick(p.axes.size());
  for (std::size_t a = p.axes.size(); a-- > 0;) {
    pick[a] = static_cast<std::size_t>(rest % p.axes[a].values.size());
    rest /= p.axes[a].values.size();
  }
  for (std::size_t a = 0; a < p.axes.size(); ++a) {
    const YAML::Node& value = p.axes[a].values[pick[a]];
    for (const std::string& k : p.axes[a].keys) {
      apply(k, value, p.axes[a].place);
      trial.varied.push_back({k, ValueText(value)});
    }
  }
  for (std::size_t r = 0; r < p.ranges.size(); ++r) {
    const Range& range = p.ranges[r];
    const double v = range.lo + (range.hi - range.lo) * Uniform01(p.random_seed, sample, r);
    const YAML::Node value(core::FormatNumber(v));
    for (const std::string& k : range.keys) {
      apply(k, value, range.place);
      trial.varied.push_back({k, core::FormatNumber(v)});
    }
  }
  for (const Fixed& f : p.extra) {
    for (const std::string& k : Split(f.key, '+')) apply(k, f.value, "");
  }
  config["name"] = p.name;

  experiments::TrialOptions options;
  try {
    options = experiments::ParseTrialConfig(core::ConfigNode::FromTree(config, p.base.string()),
                                            p.source_dir);
  } catch (const core::ConfigError& e) {
    if (!marked) return Expand(index, true);  // the same error, with the base's places
    p.Relocate(e, trial, set);
  }
  trial.config_yaml = experiments::ResolvedConfigYaml(options);
  trial.id = TrialId(trial.config_yaml, p.source_dir);
  return trial;
}

/// A trial config's error placed where the user wrote the value at fault: a node of the base
/// config has its line:column there; a value the sweep set is placed at its sweep key (the
/// longest key the problem names), a `--set` value is a usage error.
void SweepPlan::Impl::Relocate(const core::ConfigError& e, const SweepTrial& trial,
                               const std::vector<std::pair<std::string, std::string>>& set) const {
  const std::string values = Join(trial.varied);
  const std::string which = "trial " + std::to_string(trial.index);
  if (!e.place().empty() && e.file() == base.string()) {
    throw core::ConfigError(e.file(), e.place(),
                            e.problem() + " (" + which + " of sweep " + where +
                                (values.empty() ? "" : ": " + values) + ")");
  }
  const std::pair<std::string, std::string>* culprit = nullptr;
  for (const auto& s : set) {
    const bool longer = culprit == nullptr || s.first.size() > culprit->first.size();
    if (longer && e.problem().find(s.first) != std::string::npos) culprit = &s;
  }
  if (culprit != nullptr && culprit->second.empty()) {
    throw core::UsageError("--set " + culprit->first + ": " + which + ": " + e.problem());
  }
  throw core::ConfigError(where, culprit != nullptr ? culprit->second : "",
                          which + " (" + values + (values.empty() ? "" : ", ") + "base " +
                              base.filename().string() + "): " + e.problem());
}

}  // namespace teleassist::sweep
