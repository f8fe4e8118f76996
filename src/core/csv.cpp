#include "teleassist/core/csv.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <sstream>

#include "teleassist/core/atomic_file.hpp"
#include "teleassist/core/error.hpp"

namespace teleassist::core {
namespace {

std::string Trim(const std::string& s) {
  const size_t begin = s.find_first_not_of(" \t\r");
  if (begin == std::string::npos) return "";
  const size_t end = s.find_last_not_of(" \t\r");
  return s.substr(begin, end - begin + 1);
}

std::vector<std::string> SplitFields(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) fields.push_back(Trim(field));
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

}  // namespace

int CsvTable::ColumnIndex(const std::string& name) const {
  for (size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] == name) return static_cast<int>(i);
  }
  std::string have;
  for (const std::string& c : columns) have += (have.empty() ? "" : ", ") + c;
  throw FileFormatError(file, "1", "missing column '" + name + "' (header has: " + have + ")");
}

bool CsvTable::HasColumn(const std::string& name) const {
  for (const std::string& c : columns) {
    if (c == name) return true;
  }
  return false;
}

Eigen::VectorXd CsvTable::Column(const std::string& name) const {
  return values.col(ColumnIndex(name));
}

CsvTable ParseCsv(const std::string& text, const std::string& file) {
  CsvTable table;
  table.file = file;
  std::istringstream in(text);
  std::string line;
  int line_number = 0;
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    ++line_number;
    const std::string trimmed = Trim(line);
    if (trimmed.empty() || trimmed[0] == '#') continue;
    std::vector<std::string> fields = SplitFields(trimmed);
    if (table.columns.empty()) {
      for (size_t i = 0; i < fields.size(); ++i) {
        if (fields[i].empty()) {
          throw FileFormatError(file, std::to_string(line_number),
                                "header field " + std::to_string(i + 1) + " is empty");
        }
        for (size_t k = 0; k < i; ++k) {
          if (fields[k] == fields[i]) {
            throw FileFormatError(file, std::to_string(line_number),
                                  "column '" + fields[i] + "' appears twice in the header");
          }
        }
      }
      table.columns = fields;
      continue;
    }
    if (fields.size() != table.columns.size()) {
      throw FileFormatError(file, std::to_string(line_number),
                            "has " + std::to_string(fields.size()) + " fields, expected " +
                                std::to_string(table.columns.size()) + " as in the header");
    }
    std::vector<double> row(fields.size());
    for (size_t i = 0; i < fields.size(); ++i) {
      const std::string& f = fields[i];
      if (!ParseNumber(f, &row[i])) {
        throw FileFormatError(file, std::to_string(line_number),
                              "column '" + table.columns[i] + "': not a number ('" + f + "')");
      }
      if (!std::isfinite(row[i])) {
        throw FileFormatError(file, std::to_string(line_number),
                              "column '" + table.columns[i] + "': not a finite number");
      }
    }
    rows.push_back(std::move(row));
    table.line_of_row.push_back(line_number);
  }
  if (table.columns.empty()) throw FileFormatError(file, "", "empty file: no header row");
  table.values.resize(static_cast<Eigen::Index>(rows.size()),
                      static_cast<Eigen::Index>(table.columns.size()));
  for (size_t r = 0; r < rows.size(); ++r) {
    for (size_t c = 0; c < rows[r].size(); ++c) {
      table.values(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = rows[r][c];
    }
  }
  return table;
}

CsvTable ReadCsv(const std::filesystem::path& path) {
  return ParseCsv(ReadFile(path), path.string());
}

std::string FormatNumber(double value) { return fmt::format("{}", value); }

bool ParseNumber(std::string_view text, double* value) {
  double v = 0.0;
  const char* end = text.data() + text.size();
  const std::from_chars_result r = std::from_chars(text.data(), end, v);
  if (text.empty() || r.ec != std::errc() || r.ptr != end) return false;
  *value = v;
  return true;
}

bool ParseInteger(std::string_view text, long* value) {
  long v = 0;
  const char* end = text.data() + text.size();
  const std::from_chars_result r = std::from_chars(text.data(), end, v);
  if (text.empty() || r.ec != std::errc() || r.ptr != end) return false;
  *value = v;
  return true;
}

void WriteCsvRow(std::ostream& out, const Eigen::Ref<const Eigen::VectorXd>& row) {
  fmt::memory_buffer buffer;
  for (Eigen::Index i = 0; i < row.size(); ++i) {
    if (i > 0) buffer.push_back(',');
    fmt::format_to(std::back_inserter(buffer), "{}", row(i));
  }
  buffer.push_back('\n');
  out.write(buffer.data(), static_cast<std::streamsize>(buffer.size()));
}

void WriteCsvHeader(std::ostream& out, const std::vector<std::string>& columns) {
  for (size_t i = 0; i < columns.size(); ++i) out << (i > 0 ? "," : "") << columns[i];
  out << '\n';
}

}  // namespace teleassist::core
