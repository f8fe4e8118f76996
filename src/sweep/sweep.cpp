// Sweeps: expansion of a plan (sweep_plan.cpp) with the duplicate check, content-hash IDs,
// shards and the sweep manifest.
#include "teleassist/sweep/sweep.hpp"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "teleassist/core/atomic_file.hpp"
#include "teleassist/core/config.hpp"
#include "teleassist/core/csv.hpp"
#include "teleassist/core/error.hpp"
#include "teleassist/core/hash.hpp"
#include "teleassist/core/log.hpp"

namespace teleassist::sweep {
namespace {

namespace fs = std::filesystem;

std::string Join(const std::vector<KeyValue>& values) {
  std::string out;
  for (const KeyValue& kv : values) out += (out.empty() ? "" : ", ") + kv.key + "=" + kv.value;
  return out;
}

/// A trial ID (16 hex digits) as its 64 bits.
std::uint64_t IdBits(const std::string& id) {
  std::uint64_t v = 0;
  std::from_chars(id.data(), id.data() + id.size(), v, 16);
  return v;
}

/// The first two trials with one ID: the IDs that occur twice are known, the second pass finds
/// the earliest trial whose ID an earlier trial had (the sweep is refused: this is rare).
[[noreturn]] void FailDuplicate(const SweepPlan& plan, const std::vector<std::uint64_t>& sorted) {
  std::set<std::uint64_t> twice;
  for (std::size_t i = 1; i < sorted.size(); ++i) {
    if (sorted[i] == sorted[i - 1]) twice.insert(sorted[i]);
  }
  std::map<std::uint64_t, std::uint64_t> first;
  for (std::uint64_t n = 0; n < plan.size(); ++n) {
    const SweepTrial t = plan.Expand(n);
    const std::uint64_t id = IdBits(t.id);
    if (twice.count(id) == 0) continue;
    const auto [it, fresh] = first.emplace(id, n);
    if (fresh) continue;
    throw core::ConfigError(plan.file().string(), "",
                            "trials " + std::to_string(it->second) + " and " + std::to_string(n) +
                                " resolve to the same trial config (ID " + t.id + "; " +
                                Join(t.varied) +
                                "): a swept value that changes nothing, or the same value twice");
  }
  TELEASSIST_CHECK(false, "FailDuplicate(): no duplicate on the second pass");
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
  long index = 0, count = 0;
  if (slash == std::string::npos ||
      !core::ParseInteger(std::string_view(text).substr(0, slash), &index) ||
      !core::ParseInteger(std::string_view(text).substr(slash + 1), &count) || index > 1 << 30 ||
      count > 1 << 30) {
    throw core::UsageError("--shard '" + text + "': expected I/N (e.g. 2/4)");
  }
  s.index = static_cast<int>(index);
  s.count = static_cast<int>(count);
  if (s.count < 1 || s.index < 1 || s.index > s.count) {
    throw core::UsageError("--shard '" + text + "': need 1 <= I <= N");
  }
  return s;
}

void ExpandSweep(const SweepPlan& plan, const std::function<void(const SweepTrial&)>& visit,
                 bool progress) {
  std::vector<std::uint64_t> ids;  // 8 bytes per trial: the whole state kept across trials
  ids.reserve(static_cast<std::size_t>(plan.size()));
  core::Progress bar("sweep " + plan.name() + ": expanding", static_cast<long>(plan.size()),
                     !progress);
  for (std::uint64_t n = 0; n < plan.size(); ++n) {
    const SweepTrial t = plan.Expand(n);
    ids.push_back(IdBits(t.id));
    visit(t);
    bar.Update(static_cast<long>(n + 1));
  }
  std::sort(ids.begin(), ids.end());
  if (std::adjacent_find(ids.begin(), ids.end()) != ids.end()) FailDuplicate(plan, ids);
}

Sweep LoadSweep(const fs::path& file, const fs::path& source_dir,
                const std::vector<KeyValue>& extra, std::uint64_t max_trials, bool progress) {
  const SweepPlan plan = SweepPlan::Load(file, source_dir, extra, max_trials);
  Sweep sweep;
  sweep.file = plan.file();
  sweep.base = plan.base();
  sweep.name = plan.name();
  sweep.keys = plan.keys();
  sweep.random_keys = plan.random_keys();
  sweep.trials.reserve(static_cast<std::size_t>(plan.size()));
  ExpandSweep(
      plan, [&](const SweepTrial& t) { sweep.trials.push_back(t); }, progress);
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
