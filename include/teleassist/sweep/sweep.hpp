#pragma once
/// @file
/// Sweeps over trial configs (`teleassist sweep <sweep.yaml>`): a base trial config, a grid of
/// dotted trial-config keys and their values, and optional seeded random samples, expanded into
/// trial configs with content-hash IDs. docs/FORMATS.md describes the sweep file:
///
///   name: delay_mode                    # optional, default: the file's stem
///   base: ../valve_ac.yaml              # the base trial config, relative to this file
///   set: {time_limit_s: 30}             # optional: fixed keys for every trial
///   grid:                               # cartesian product, keys in file order,
///     uplink.delay_s+downlink.delay_s: [0.25, 0.5, 1]   # '+': one value for several keys
///     assistance.mode: [dc, sc, ac]
///     seed: [1, 2, 3]                   # the last key varies fastest
///   random:                             # optional: seeded samples, innermost
///     samples: 4
///     seed: 7
///     uniform: {operator.scripted.perception.valve_angle_deg: [-30, 30]}
///   max_trials: 100000                  # optional: refuse a larger sweep (default 10^5)
///
/// Every expanded trial config is the base with the keys set, parsed by
/// experiments::ParseTrialConfig (so unknown keys and bad values are refused there, and the error
/// names the sweep file, the key and the value). Its ID is the FNV-1a 64 hash (16 hex digits) of
/// its resolved config (experiments::ResolvedConfigYaml) with the project's source folder written
/// as
/// `${source}`, so IDs do not depend on where the checkout lives.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace teleassist::sweep {

/// One `key=value` setting of a trial-config key (dotted path from the config's root).
struct KeyValue {
  std::string key;    ///< e.g. `uplink.delay_s`; `a+b` sets both a and b
  std::string value;  ///< YAML text of the value (a scalar as written, or flow YAML)
};

/// One expanded trial.
struct SweepTrial {
  int index = 0;                 ///< position in the expansion order
  std::string id;                ///< 16 hex digits, the hash of `canonical_config`
  std::vector<KeyValue> varied;  ///< the swept keys and this trial's values, in sweep-key order
  std::string config_yaml;  ///< the resolved trial config (absolute paths): what the trial runs
};

/// A sweep file, expanded.
struct Sweep {
  std::filesystem::path file;     ///< the sweep file
  std::filesystem::path base;     ///< the base trial config (absolute)
  std::string name;               ///< `name:` or the file's stem
  std::vector<std::string> keys;  ///< the swept keys: the grid's in order, then the random ones
  std::vector<std::string> random_keys;  ///< the subset of `keys` sampled at random
  std::vector<SweepTrial> trials;        ///< in expansion order
};

/// A sweep's trial count is refused above this unless `max_trials:` (sweep file) or
/// `--max-trials` say otherwise; a run holds every trial's resolved config (a few kB each).
constexpr std::uint64_t kDefaultMaxTrials = 100000;
/// The largest `max_trials` (trial indices are ints).
constexpr std::uint64_t kMaxTrialsCeiling = 1000000000;

/// A sweep file read and checked but not expanded: O(grid values) memory whatever the count.
/// Trial n is expanded on demand in O(1) of the count (its grid position by mixed-radix digits,
/// its random sample from the seeded stream at n), so a listing streams.
class SweepPlan {
 public:
  /// Reads and checks the sweep file and its base config, counts the trials. `extra` are settings
  /// applied to every trial after the grid (the `--set` of `teleassist regress`); `source_dir` is
  /// the project's folder (defaults, `${source}` in IDs); `max_trials` > 0 overrides the file's
  /// `max_trials` (default kDefaultMaxTrials).
  /// @throws core::MissingInputError (66) for a missing sweep or base file; core::ConfigError
  ///         (65) naming the sweep file, line:column, the key and the problem for a bad sweep
  ///         file, and for a count above the limit (the count and the limit in the message);
  ///         core::UsageError for a bad `extra` value or `max_trials`.
  static SweepPlan Load(const std::filesystem::path& file, const std::filesystem::path& source_dir,
                        const std::vector<KeyValue>& extra = {}, std::uint64_t max_trials = 0);

  std::uint64_t size() const;
  /// Trial `index` (< size()), resolved. @throws core::ConfigError for a bad trial config: at the
  /// base config's line:column when the problem is at a key of the base, else at the sweep
  /// file's key that set the value (the trial's index and values in the message);
  /// core::UsageError when it is a value of `extra`.
  SweepTrial Expand(std::uint64_t index) const;

  const std::filesystem::path& file() const;
  const std::filesystem::path& base() const;
  const std::string& name() const;
  const std::vector<std::string>& keys() const;
  const std::vector<std::string>& random_keys() const;

 private:
  struct Impl;
  std::shared_ptr<const Impl> impl_;
};

/// Expands every trial in order, handing each to `visit` (one trial alive at a time), then checks
/// that no two trials resolve to the same config (8 bytes per trial; a duplicate is a ConfigError
/// naming both indices). `progress`: a progress line on stderr while it takes long.
void ExpandSweep(const SweepPlan& plan, const std::function<void(const SweepTrial&)>& visit,
                 bool progress = false);

/// Reads and expands a sweep file into memory (SweepPlan::Load, then ExpandSweep).
/// @throws as SweepPlan::Load and ExpandSweep.
Sweep LoadSweep(const std::filesystem::path& file, const std::filesystem::path& source_dir,
                const std::vector<KeyValue>& extra = {}, std::uint64_t max_trials = 0,
                bool progress = false);

/// FNV-1a 64-bit hash as 16 lowercase hex digits (also in trial manifests).
std::string Fnv1a64(const std::string& text);
/// The trial ID of a resolved config: Fnv1a64 of it with `source_dir` replaced by `${source}`.
std::string TrialId(const std::string& resolved_config, const std::filesystem::path& source_dir);

/// `key=value` from the command line. @throws core::UsageError without '=' or with an empty key.
KeyValue ParseKeyValue(const std::string& text);

/// A slice of a sweep: shard `index` of `count` (1-based) holds the trials whose index mod count
/// is index − 1 (round robin, so every shard gets a mix of the grid's conditions).
struct Shard {
  int index = 1, count = 1;
  bool Contains(int trial_index) const { return trial_index % count == index - 1; }
};
/// `I/N` with 1 ≤ I ≤ N. @throws core::UsageError otherwise.
Shard ParseShard(const std::string& text);

/// The sweep manifest (`sweep.json`): name, files, keys, and every trial's index, ID and values.
std::string ManifestJson(const Sweep& sweep);

/// What a manifest in a sweep folder lists (read back by `report`).
struct ManifestEntry {
  int index = 0;
  std::string id;
  std::vector<KeyValue> varied;
};
struct Manifest {
  std::string name;
  std::vector<std::string> keys, random_keys;
  std::vector<ManifestEntry> trials;
};
/// @throws core::MissingInputError without `dir/sweep.json`; core::FileFormatError when malformed.
Manifest ReadManifest(const std::filesystem::path& dir);

}  // namespace teleassist::sweep
