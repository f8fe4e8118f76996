// A trial config with `--set key=value` settings applied over it (`teleassist trial --set`): the
// key paths and validation of a sweep's `set:`, errors naming the setting.
#include <yaml-cpp/yaml.h>

#include "teleassist/core/config.hpp"
#include "teleassist/core/error.hpp"
#include "teleassist/experiments/trial.hpp"

namespace teleassist::experiments {
namespace {

std::vector<std::string> Keys(const std::string& key) {
  std::vector<std::string> keys(1);
  for (const char c : key) {
    if (c == '+') {
      keys.emplace_back();
    } else {
      keys.back() += c;
    }
  }
  return keys;
}

std::string Text(const ConfigSetting& s) { return "--set " + s.key + "=" + s.value; }

// the setting a problem is about: the one whose key the message names (the longest, when several
// do), or the only one
const ConfigSetting* SettingOf(const std::vector<ConfigSetting>& settings,
                               const std::string& problem) {
  const ConfigSetting* best = nullptr;
  std::size_t matched = 0;
  for (const ConfigSetting& s : settings) {
    for (const std::string& k : Keys(s.key)) {
      if (k.size() > matched && problem.find(k) != std::string::npos) {
        best = &s;
        matched = k.size();
      }
    }
  }
  return best != nullptr || settings.size() != 1 ? best : &settings.front();
}

}  // namespace

TrialOptions LoadTrialConfig(const std::filesystem::path& file,
                             const std::filesystem::path& source_dir,
                             const std::vector<ConfigSetting>& settings) {
  if (settings.empty()) return LoadTrialConfig(file, source_dir);
  core::ConfigNode::LoadFile(file);  // the file's own errors: 66, or 65 with line:column
  YAML::Node root = YAML::LoadFile(file.string());
  if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap())
    throw core::ConfigError(file.string(), "", "a trial config must be a map of keys");
  for (const ConfigSetting& s : settings) {
    YAML::Node value;
    try {
      value = YAML::Load(s.value);
    } catch (const YAML::Exception& e) {
      throw core::UsageError(Text(s) + ": the value is not valid YAML: " + e.msg);
    }
    for (const std::string& k : Keys(s.key)) {
      const std::string problem = core::SetConfigKey(root, k, value);
      if (!problem.empty()) throw core::UsageError(Text(s) + ": " + problem);
    }
  }
  try {
    return ParseTrialConfig(core::ConfigNode::FromTree(root, file.string()), source_dir);
  } catch (const core::ConfigError& e) {
    // the file's nodes keep their line:column; the settings' have none
    const ConfigSetting* s = e.place().empty() ? SettingOf(settings, e.problem()) : nullptr;
    if (s == nullptr) throw;
    throw core::UsageError(Text(*s) + ": " + e.problem());
  }
}

}  // namespace teleassist::experiments
