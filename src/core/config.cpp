#include "teleassist/core/config.hpp"

#include <charconv>
#include <cmath>

#include "teleassist/core/atomic_file.hpp"
#include "teleassist/core/error.hpp"

namespace teleassist::core {
namespace {

std::string PlaceOf(const YAML::Mark& mark) {
  if (mark.line < 0) return "";
  return std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
}

// a copy of `node` built from new nodes (YAML::Clone keeps a mark of line 1, column 1)
YAML::Node Rebuilt(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Map: {
      YAML::Node map(YAML::NodeType::Map);
      for (YAML::const_iterator it = node.begin(); it != node.end(); ++it) {
        map[it->first.Scalar()] = Rebuilt(it->second);
      }
      return map;
    }
    case YAML::NodeType::Sequence: {
      YAML::Node list(YAML::NodeType::Sequence);
      for (const YAML::Node& element : node) list.push_back(Rebuilt(element));
      return list;
    }
    case YAML::NodeType::Scalar:
      return YAML::Node(node.Scalar());
    default:
      return YAML::Node(YAML::NodeType::Null);
  }
}

std::vector<std::string> SplitDotted(const std::string& text) {
  std::vector<std::string> parts(1);
  for (const char c : text) {
    if (c == '.') {
      parts.emplace_back();
    } else {
      parts.back() += c;
    }
  }
  return parts;
}

std::string JoinKeys(const std::vector<std::string>& keys) {
  std::string out;
  for (const std::string& k : keys) out += (out.empty() ? "" : ", ") + k;
  return out;
}

}  // namespace

ConfigNode::ConfigNode(YAML::Node node, std::shared_ptr<const std::string> file, std::string path)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {}

ConfigNode ConfigNode::LoadFile(const std::filesystem::path& path) {
  return Parse(ReadFile(path), path.string());
}

ConfigNode ConfigNode::Parse(const std::string& text, const std::string& file) {
  try {
    return ConfigNode(YAML::Load(text), std::make_shared<const std::string>(file), "");
  } catch (const YAML::Exception& e) {
    throw ConfigError(file, PlaceOf(e.mark), "not valid YAML: " + e.msg);
  }
}

ConfigNode ConfigNode::FromNode(YAML::Node root, const std::string& file) {
  return ConfigNode(std::move(root), std::make_shared<const std::string>(file), "");
}

std::string ConfigNode::Place() const { return node_ ? PlaceOf(node_.Mark()) : ""; }

void ConfigNode::Fail(const std::string& problem) const {
  throw ConfigError(*file_, Place(), path_.empty() ? problem : path_ + ": " + problem);
}

bool ConfigNode::Has(const std::string& key) const {
  return node_.IsMap() && static_cast<bool>(node_[key]);
}

std::vector<std::string> ConfigNode::Keys() const {
  std::vector<std::string> keys;
  if (!node_.IsMap()) return keys;
  for (YAML::const_iterator it = node_.begin(); it != node_.end(); ++it) {
    keys.push_back(it->first.as<std::string>());
  }
  return keys;
}

void ConfigNode::ExpectKeys(std::initializer_list<const char*> allowed) const {
  std::vector<std::string> keys;
  for (const char* k : allowed) keys.emplace_back(k);
  ExpectKeys(keys);
}

void ConfigNode::ExpectKeys(const std::vector<std::string>& allowed) const {
  if (!node_.IsMap()) Fail("expected a map with keys: " + JoinKeys(allowed));
  for (YAML::const_iterator it = node_.begin(); it != node_.end(); ++it) {
    const std::string key = it->first.as<std::string>();
    bool known = false;
    for (const std::string& a : allowed) known = known || a == key;
    if (!known) {
      const std::string where = path_.empty() ? key : path_ + "." + key;
      throw ConfigError(*file_, PlaceOf(it->first.Mark()),
                        "unknown key '" + where + "' (expected one of: " + JoinKeys(allowed) + ")");
    }
  }
}

ConfigNode ConfigNode::Child(const std::string& key) const {
  if (!node_.IsMap()) Fail("expected a map containing '" + key + "'");
  YAML::Node child = node_[key];
  if (!child) Fail("missing key '" + key + "'");
  return ConfigNode(child, file_, path_.empty() ? key : path_ + "." + key);
}

std::vector<ConfigNode> ConfigNode::Elements() const {
  if (!node_.IsSequence()) Fail("expected a list");
  std::vector<ConfigNode> out;
  for (size_t i = 0; i < node_.size(); ++i) {
    out.push_back(ConfigNode(node_[i], file_, path_ + "[" + std::to_string(i) + "]"));
  }
  return out;
}

double ConfigNode::AsDouble() const {
  if (!node_.IsScalar()) Fail("expected a number");
  const std::string s = node_.Scalar();
  double value = 0.0;
  const char* end = s.data() + s.size();
  std::from_chars_result r = std::from_chars(s.data(), end, value);
  if (s.empty() || r.ec != std::errc() || r.ptr != end || !std::isfinite(value)) {
    Fail("expected a finite number, got '" + s + "'");
  }
  return value;
}

int ConfigNode::AsInt() const {
  if (!node_.IsScalar()) Fail("expected an integer");
  const std::string s = node_.Scalar();
  int value = 0;
  const char* end = s.data() + s.size();
  std::from_chars_result r = std::from_chars(s.data(), end, value);
  if (s.empty() || r.ec != std::errc() || r.ptr != end)
    Fail("expected an integer, got '" + s + "'");
  return value;
}

bool ConfigNode::AsBool() const {
  if (!node_.IsScalar()) Fail("expected true or false");
  const std::string s = node_.Scalar();
  if (s == "true") return true;
  if (s == "false") return false;
  Fail("expected true or false, got '" + s + "'");
}

std::string ConfigNode::AsString() const {
  if (!node_.IsScalar()) Fail("expected a string");
  return node_.Scalar();
}

Eigen::VectorXd ConfigNode::AsVector(int size) const {
  if (!node_.IsSequence()) Fail("expected a list of numbers");
  const std::vector<ConfigNode> elements = Elements();
  if (size >= 0 && static_cast<int>(elements.size()) != size) {
    Fail("expected " + std::to_string(size) + " numbers, got " + std::to_string(elements.size()));
  }
  Eigen::VectorXd v(static_cast<Eigen::Index>(elements.size()));
  for (size_t i = 0; i < elements.size(); ++i)
    v(static_cast<Eigen::Index>(i)) = elements[i].AsDouble();
  return v;
}

double ConfigNode::GetDouble(const std::string& key) const { return Child(key).AsDouble(); }
double ConfigNode::GetDouble(const std::string& key, double fallback) const {
  return Has(key) ? Child(key).AsDouble() : fallback;
}
int ConfigNode::GetInt(const std::string& key) const { return Child(key).AsInt(); }
int ConfigNode::GetInt(const std::string& key, int fallback) const {
  return Has(key) ? Child(key).AsInt() : fallback;
}
bool ConfigNode::GetBool(const std::string& key) const { return Child(key).AsBool(); }
bool ConfigNode::GetBool(const std::string& key, bool fallback) const {
  return Has(key) ? Child(key).AsBool() : fallback;
}
std::string ConfigNode::GetString(const std::string& key) const { return Child(key).AsString(); }
std::string ConfigNode::GetString(const std::string& key, const std::string& fallback) const {
  return Has(key) ? Child(key).AsString() : fallback;
}
Eigen::VectorXd ConfigNode::GetVector(const std::string& key, int size) const {
  return Child(key).AsVector(size);
}
Eigen::VectorXd ConfigNode::GetVector(const std::string& key,
                                      const Eigen::VectorXd& fallback) const {
  return Has(key) ? Child(key).AsVector(static_cast<int>(fallback.size())) : fallback;
}

std::string SetConfigKey(YAML::Node root, const std::string& dotted, const YAML::Node& value) {
  const std::vector<std::string> parts = SplitDotted(dotted);
  for (const std::string& p : parts) {
    if (p.empty()) return "'" + dotted + "' is not a dotted key path (an empty part)";
  }
  YAML::Node cur = root;
  std::string prefix;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    prefix += (i ? "." : "") + parts[i];
    const YAML::Node next = cur[parts[i]];
    if (!next.IsDefined() || next.IsNull()) {
      cur[parts[i]] = YAML::Node(YAML::NodeType::Map);
    } else if (!next.IsMap()) {
      return "'" + prefix + "' is a value, not a section, so '" + dotted + "' cannot be set";
    }
    YAML::Node child = cur[parts[i]];
    cur.reset(child);
  }
  cur[parts.back()] = Rebuilt(value);
  return "";
}

}  // namespace teleassist::core
