#pragma once
/// @file
/// YAML configuration with errors that name the file, the line:column and the key path, and that
/// refuse unknown keys (a typo never falls back to a default).
///
///   const ConfigNode root = ConfigNode::LoadFile("trial.yaml");
///   root.ExpectKeys({"workcell", "duration_s"});
///   const double duration = root.GetDouble("duration_s", 10.0);   // default when absent
///   const ConfigNode workcell = root.Child("workcell");           // ConfigError when absent

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace teleassist::core {

class ConfigNode {
 public:
  /// @throws MissingInputError when the file cannot be read; ConfigError (file:line:col) on bad
  /// YAML.
  static ConfigNode LoadFile(const std::filesystem::path& path);
  /// Same from text; `file` is used in messages.
  static ConfigNode Parse(const std::string& text, const std::string& file);
  /// A tree assembled in code from parts of checked documents (a sweep's trial: its base config
  /// with the swept values set). No document check; nodes without a mark have no place.
  static ConfigNode FromTree(YAML::Node root, const std::string& file);

  /// The yaml-cpp node (to copy a subtree into another document).
  const YAML::Node& yaml() const { return node_; }

  const std::string& file() const { return *file_; }
  /// Key path from the root, e.g. `workcell.valve.angle`; empty at the root.
  const std::string& path() const { return path_; }
  /// `line:column` (1-based) of this node in the file.
  std::string Place() const;

  bool IsMap() const { return node_.IsMap(); }
  bool IsNull() const { return !node_ || node_.IsNull(); }
  bool Has(const std::string& key) const;
  /// Keys of a map, in file order.
  std::vector<std::string> Keys() const;
  /// @throws ConfigError naming the first key not in `allowed` and listing the allowed keys;
  ///         also when this node is not a map.
  void ExpectKeys(std::initializer_list<const char*> allowed) const;
  void ExpectKeys(const std::vector<std::string>& allowed) const;

  /// @throws ConfigError when the key is absent.
  ConfigNode Child(const std::string& key) const;
  /// Elements of a sequence. @throws ConfigError when this is not a sequence.
  std::vector<ConfigNode> Elements() const;

  // typed values of a child key; the one-argument forms require the key, the others default
  double GetDouble(const std::string& key) const;
  double GetDouble(const std::string& key, double fallback) const;
  int GetInt(const std::string& key) const;
  int GetInt(const std::string& key, int fallback) const;
  bool GetBool(const std::string& key) const;
  bool GetBool(const std::string& key, bool fallback) const;
  std::string GetString(const std::string& key) const;
  std::string GetString(const std::string& key, const std::string& fallback) const;
  /// A sequence of numbers; `size` < 0 accepts any length. @throws ConfigError on a wrong length.
  Eigen::VectorXd GetVector(const std::string& key, int size = -1) const;
  Eigen::VectorXd GetVector(const std::string& key, const Eigen::VectorXd& fallback) const;

  /// This node's own value.
  double AsDouble() const;
  int AsInt() const;
  /// An integer 0 .. 2^64 − 1 (seeds).
  std::uint64_t AsUint64() const;
  bool AsBool() const;
  std::string AsString() const;
  Eigen::VectorXd AsVector(int size = -1) const;

  /// A ConfigError at this node: `file:line:col: <path>: <problem>`.
  [[noreturn]] void Fail(const std::string& problem) const;
  /// The "parse the section, check the values, fail at the key" shape: a ConfigError at the key
  /// `key_path` below this node (dotted, e.g. `fitts.a_s`, each section on the way present and not
  /// null) when the file gives that key, else at this node as `<key_path> <problem>` (a value the
  /// check found wrong came from a default or from another key).
  [[noreturn]] void FailAtKey(const std::string& key_path, const std::string& problem) const;

 private:
  ConfigNode(YAML::Node node, std::shared_ptr<const std::string> file, std::string path);

  YAML::Node node_;
  std::shared_ptr<const std::string> file_;
  std::string path_;
};

/// `text` as an error message may echo it: at most `max_bytes` bytes (cut on a character
/// boundary, then "… (N bytes)"), control characters and bytes that are not UTF-8 as `\xNN`.
std::string EchoValue(std::string_view text, std::size_t max_bytes = 200);
/// Sets the dotted key `a.b.c` in `root` to a copy of `value`, creating sections as needed (the
/// `set:` of sweeps, `teleassist trial --set`). The copy is made of new nodes, so that errors about
/// it carry no line:column of the text it was parsed from. Returns "" or the problem (an empty
/// part, or a part that is a value, not a section).
std::string SetConfigKey(YAML::Node root, const std::string& dotted, const YAML::Node& value);

}  // namespace teleassist::core
