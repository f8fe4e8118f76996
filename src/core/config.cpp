#include "teleassist/core/config.hpp"

#include <yaml-cpp/depthguard.h>

#include <charconv>
#include <cmath>
#include <unordered_map>

#include "teleassist/core/atomic_file.hpp"
#include "teleassist/core/error.hpp"

namespace teleassist::core {
namespace {

/// A config nests at most this deep (the root map is level 0): deeper is an authoring error, and
/// the limit keeps every recursive walk of a node tree small.
constexpr int kMaxDepth = 64;
/// Values visited by the check, aliases followed: a "billion laughs" document stops here.
constexpr long kMaxValues = 1000000;

std::string PlaceOf(const YAML::Mark& mark) {
  if (mark.line < 0) return "";
  return std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
}

/// Length of the UTF-8 sequence at text[at], or 0 when it is not valid (truncated, overlong, a
/// surrogate, above U+10FFFF, a stray continuation byte).
std::size_t Utf8SequenceAt(std::string_view text, std::size_t at) {
  const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(text[i]); };
  const unsigned char b0 = byte(at);
  if (b0 < 0x80) return 1;
  std::size_t n = 0;
  unsigned lo = 0x80, hi = 0xbf;  // the allowed range of the second byte
  if (b0 >= 0xc2 && b0 <= 0xdf) {
    n = 2;
  } else if (b0 >= 0xe0 && b0 <= 0xef) {
    n = 3;
    if (b0 == 0xe0) lo = 0xa0;  // overlong
    if (b0 == 0xed) hi = 0x9f;  // surrogates
  } else if (b0 >= 0xf0 && b0 <= 0xf4) {
    n = 4;
    if (b0 == 0xf0) lo = 0x90;  // overlong
    if (b0 == 0xf4) hi = 0x8f;  // above U+10FFFF
  } else {
    return 0;
  }
  if (at + n > text.size()) return 0;
  if (byte(at + 1) < lo || byte(at + 1) > hi) return 0;
  for (std::size_t i = 2; i < n; ++i) {
    if (byte(at + i) < 0x80 || byte(at + i) > 0xbf) return 0;
  }
  return n;
}

/// Offset of the first byte that is not valid UTF-8, or npos.
std::size_t FirstInvalidUtf8(std::string_view text) {
  for (std::size_t at = 0; at < text.size();) {
    const std::size_t n = Utf8SequenceAt(text, at);
    if (n == 0) return at;
    at += n;
  }
  return std::string_view::npos;
}

std::string Hex(unsigned char byte) {
  static const char* const digits = "0123456789abcdef";
  return std::string("0x") + digits[byte >> 4] + digits[byte & 15];
}

/// The checks every document passes before any reader sees it: keys are unique plain values, text
/// is UTF-8, nesting and size are bounded. Errors are at the offending node's line:column.
class DocumentCheck {
 public:
  explicit DocumentCheck(const std::string& file) : file_(file) {}

  void Node(const YAML::Node& node, const std::string& path, int depth) {
    if (++values_ > kMaxValues) {
      Fail(node.Mark(), path,
           "more than " + std::to_string(kMaxValues) +
               " values (counting every alias): a config is far smaller");
    }
    if (depth > kMaxDepth) {
      Fail(node.Mark(), path,
           "nested more than " + std::to_string(kMaxDepth) +
               " levels deep (a config nests at most " + std::to_string(kMaxDepth) + ")");
    }
    if (node.IsScalar()) {
      Text(node.Scalar(), node.Mark(), path, "the value");
    } else if (node.IsSequence()) {
      for (std::size_t i = 0; i < node.size(); ++i) {
        Node(node[i], path + "[" + std::to_string(i) + "]", depth + 1);
      }
    } else if (node.IsMap()) {
      Map(node, path, depth);
    }
  }

 private:
  void Map(const YAML::Node& node, const std::string& path, int depth) {
    std::unordered_map<std::string, YAML::Mark> seen;
    for (YAML::const_iterator it = node.begin(); it != node.end(); ++it) {
      const YAML::Node key = it->first;  // a copy: `it->` is a proxy that dies here
      if (!key.IsScalar()) {
        Fail(key.Mark(), path, "a map key must be a plain value (text or a number)");
      }
      const std::string& name = key.Scalar();
      Text(name, key.Mark(), path, "a key");
      const std::string child = path.empty() ? name : path + "." + name;
      const auto [first, fresh] = seen.emplace(name, key.Mark());
      if (!fresh) {
        throw ConfigError(file_, PlaceOf(key.Mark()),
                          "key '" + EchoValue(child) + "' appears twice, at " +
                              PlaceOf(first->second) + " and " + PlaceOf(key.Mark()));
      }
      Node(it->second, child, depth + 1);
    }
  }

  void Text(const std::string& text, const YAML::Mark& mark, const std::string& path,
            const char* what) {
    const std::size_t bad = FirstInvalidUtf8(text);
    if (bad == std::string_view::npos) return;
    Fail(mark, path,
         "not valid UTF-8 (byte " + Hex(static_cast<unsigned char>(text[bad])) + " at offset " +
             std::to_string(bad) + " of " + what + ")");
  }

  [[noreturn]] void Fail(const YAML::Mark& mark, const std::string& path,
                         const std::string& problem) const {
    throw ConfigError(file_, PlaceOf(mark), path.empty() ? problem : path + ": " + problem);
  }

  const std::string& file_;
  long values_ = 0;
};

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
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::DeepRecursion& e) {
    // yaml-cpp's own guard (its message is "bad file")
    throw ConfigError(file, PlaceOf(e.mark),
                      "nested more than " + std::to_string(kMaxDepth) +
                          " levels deep (a config nests at most " + std::to_string(kMaxDepth) +
                          ")");
  } catch (const YAML::Exception& e) {
    throw ConfigError(file, PlaceOf(e.mark), "not valid YAML: " + EchoValue(e.msg));
  }
  DocumentCheck(file).Node(root, "", 0);
  return ConfigNode(std::move(root), std::make_shared<const std::string>(file), "");
}

ConfigNode ConfigNode::FromTree(YAML::Node root, const std::string& file) {
  return ConfigNode(std::move(root), std::make_shared<const std::string>(file), "");
}

std::string ConfigNode::Place() const { return node_ ? PlaceOf(node_.Mark()) : ""; }

void ConfigNode::Fail(const std::string& problem) const {
  throw ConfigError(*file_, Place(), path_.empty() ? problem : path_ + ": " + problem);
}

void ConfigNode::FailAtKey(const std::string& key_path, const std::string& problem) const {
  ConfigNode at = *this;
  bool found = true;
  for (std::size_t begin = 0; found;) {
    const std::size_t dot = key_path.find('.', begin);
    const std::string key = key_path.substr(begin, dot == std::string::npos ? dot : dot - begin);
    found = at.Has(key);
    if (!found) break;
    at = at.Child(key);
    if (dot == std::string::npos) at.Fail(problem);
    found = !at.IsNull();
    begin = dot + 1;
  }
  Fail(key_path + " " + problem);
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
      throw ConfigError(
          *file_, PlaceOf(it->first.Mark()),
          "unknown key '" + EchoValue(where) + "' (expected one of: " + JoinKeys(allowed) + ")");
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
    Fail("expected a finite number, got '" + EchoValue(s) + "'");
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
    Fail("expected an integer, got '" + EchoValue(s) + "'");
  return value;
}

std::uint64_t ConfigNode::AsUint64() const {
  if (!node_.IsScalar()) Fail("expected an integer");
  const std::string s = node_.Scalar();
  std::uint64_t value = 0;
  const char* end = s.data() + s.size();
  std::from_chars_result r = std::from_chars(s.data(), end, value);  // no sign accepted
  if (s.empty() || r.ec != std::errc() || r.ptr != end) {
    Fail("expected an integer 0..18446744073709551615, got '" + EchoValue(s) + "'");
  }
  return value;
}

std::string EchoValue(std::string_view text, std::size_t max_bytes) {
  std::string out;
  for (std::size_t at = 0; at < text.size();) {
    const std::size_t n = Utf8SequenceAt(text, at);
    const unsigned char b = static_cast<unsigned char>(text[at]);
    const bool escape = n == 0 || b < 0x20 || b == 0x7f;
    const std::string piece = escape ? "\\x" + Hex(b).substr(2) : std::string(text.substr(at, n));
    if (out.size() + piece.size() > max_bytes) {
      return out + "\xe2\x80\xa6 (" + std::to_string(text.size()) + " bytes)";
    }
    out += piece;
    at += escape ? 1 : n;
  }
  return out;
}

bool ConfigNode::AsBool() const {
  if (!node_.IsScalar()) Fail("expected true or false");
  const std::string s = node_.Scalar();
  if (s == "true") return true;
  if (s == "false") return false;
  Fail("expected true or false, got '" + EchoValue(s) + "'");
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
