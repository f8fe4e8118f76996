#pragma once
/// @file
/// Numeric CSV tables with a header row: read with line-accurate errors, written deterministically.

#include <Eigen/Core>
#include <filesystem>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace teleassist::core {

/// A numeric table read from a CSV file with a header row.
struct CsvTable {
  std::string file;                  ///< file name as given, for error messages
  std::vector<std::string> columns;  ///< header names, in file order
  Eigen::MatrixXd values;            ///< rows × columns
  std::vector<int> line_of_row;      ///< 1-based line number of every data row

  /// Index of a column. @throws FileFormatError naming the file and the missing column.
  int ColumnIndex(const std::string& name) const;
  bool HasColumn(const std::string& name) const;
  /// Values of a column by name. @throws FileFormatError when absent.
  Eigen::VectorXd Column(const std::string& name) const;
};

/// Reads a CSV file whose first line is a header and whose other lines are numbers.
/// Blank lines and lines starting with '#' are skipped.
/// @throws MissingInputError when the file cannot be read; FileFormatError
///         (`demo_3.csv:57: column 'qw': not a number`) on any malformed line.
CsvTable ReadCsv(const std::filesystem::path& path);
/// Same, from text already in memory; `file` is used in messages.
CsvTable ParseCsv(const std::string& text, const std::string& file);

/// Formats a double so that it reads back to the same value (shortest round-trip form);
/// the same value always gives the same text, so logs are byte-identical across runs.
std::string FormatNumber(double value);

/// `text` as a number when the whole of it is one (std::from_chars: no leading space or '+', "nan"
/// and "inf" are numbers, an out-of-range value is not): the reader of FormatNumber's text, of CSV
/// fields, sweep values and baselines. False (and *value untouched) otherwise.
bool ParseNumber(std::string_view text, double* value);
/// Same for a whole decimal integer (an optional '-', digits).
bool ParseInteger(std::string_view text, long* value);

/// Writes a header and rows with FormatNumber.
void WriteCsvRow(std::ostream& out, const Eigen::Ref<const Eigen::VectorXd>& row);
void WriteCsvHeader(std::ostream& out, const std::vector<std::string>& columns);

}  // namespace teleassist::core
