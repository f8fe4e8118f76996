#pragma once
/// @file
/// A small block-style YAML writer for resolved configs: nested maps, numbers in shortest
/// round-trip form (core::FormatNumber, so a config read back gives every value bit for bit), flow
/// sequences of numbers, double-quoted strings and optional comment lines above keys (what
/// `--print-defaults` shows). Kept by hand because yaml-cpp's emitter does not keep comments.
#include <Eigen/Core>
#include <sstream>
#include <string>

#include "teleassist/core/csv.hpp"

namespace teleassist::core {

class YamlWriter {
 public:
  explicit YamlWriter(bool comments) : comments_(comments) {}
  void Begin(const char* key, const char* comment = nullptr) {
    Key(key, comment);
    out_ << '\n';
    ++depth_;
  }
  void End() { --depth_; }
  void Number(const char* key, double v, const char* comment = nullptr) {
    Key(key, comment);
    out_ << ' ' << core::FormatNumber(v) << '\n';
  }
  void Int(const char* key, long v, const char* comment = nullptr) {
    Key(key, comment);
    out_ << ' ' << v << '\n';
  }
  void Bool(const char* key, bool v, const char* comment = nullptr) {
    Key(key, comment);
    out_ << ' ' << (v ? "true" : "false") << '\n';
  }
  void String(const char* key, const std::string& v, const char* comment = nullptr) {
    Key(key, comment);
    out_ << " \"";
    for (const char c : v) {
      if (c == '"' || c == '\\') out_ << '\\';
      out_ << c;
    }
    out_ << "\"\n";
  }
  void Vector(const char* key, const Eigen::Ref<const Eigen::VectorXd>& v,
              const char* comment = nullptr, double scale = 1.0) {
    Key(key, comment);
    out_ << " [";
    for (Eigen::Index i = 0; i < v.size(); ++i) {
      out_ << (i ? ", " : "") << core::FormatNumber(v(i) * scale);
    }
    out_ << "]\n";
  }
  /// A key whose value the caller writes as flow text (ending the line).
  void Raw(const char* key, const std::string& flow, const char* comment = nullptr) {
    Key(key, comment);
    out_ << ' ' << flow << '\n';
  }
  std::string Text() const { return out_.str(); }

 private:
  void Key(const char* key, const char* comment) {
    const std::string indent(static_cast<std::size_t>(2 * depth_), ' ');
    if (comments_ && comment != nullptr) out_ << indent << "# " << comment << '\n';
    out_ << indent << key << ':';
  }
  std::ostringstream out_;
  bool comments_;
  int depth_ = 0;
};

}  // namespace teleassist::core
