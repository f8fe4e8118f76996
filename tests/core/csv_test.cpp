#include "teleassist/core/csv.hpp"

#include <gtest/gtest.h>

#include <sstream>

#include "teleassist/core/error.hpp"

namespace teleassist::core {
namespace {

TEST(CsvTest, ParsesHeaderAndRows) {
  const CsvTable t = ParseCsv("t,x\n# comment\n0.1,2\n\n0.2,-3e-2\n", "a.csv");
  ASSERT_EQ(t.columns.size(), 2u);
  ASSERT_EQ(t.values.rows(), 2);
  EXPECT_DOUBLE_EQ(t.values(1, 1), -0.03);
  EXPECT_EQ(t.line_of_row[1], 5);
  EXPECT_DOUBLE_EQ(t.Column("x")(0), 2.0);
}

TEST(CsvTest, NotANumberNamesLineAndColumn) {
  try {
    ParseCsv("t,qw\n0.1,1\n0.2,abc\n", "demo_3.csv");
    FAIL();
  } catch (const FileFormatError& e) {
    EXPECT_STREQ(e.what(), "demo_3.csv:3: column 'qw': not a number ('abc')");
    EXPECT_EQ(e.code(), ExitCode::kDataError);
  }
}

TEST(CsvTest, WrongFieldCount) {
  EXPECT_THROW(ParseCsv("a,b\n1,2,3\n", "f.csv"), FileFormatError);
  try {
    ParseCsv("a,b\n1\n", "f.csv");
  } catch (const FileFormatError& e) {
    EXPECT_STREQ(e.what(), "f.csv:2: has 1 fields, expected 2 as in the header");
  }
}

TEST(CsvTest, MissingColumnListsHeader) {
  const CsvTable t = ParseCsv("a,b\n1,2\n", "f.csv");
  try {
    t.Column("z");
    FAIL();
  } catch (const FileFormatError& e) {
    EXPECT_STREQ(e.what(), "f.csv:1: missing column 'z' (header has: a, b)");
  }
}

TEST(CsvTest, RejectsNonFiniteAndEmpty) {
  EXPECT_THROW(ParseCsv("a\ninf\n", "f.csv"), FileFormatError);
  EXPECT_THROW(ParseCsv("a\nnan\n", "f.csv"), FileFormatError);
  EXPECT_THROW(ParseCsv("", "f.csv"), FileFormatError);
  EXPECT_THROW(ParseCsv("a,a\n1,2\n", "f.csv"), FileFormatError);
}

TEST(CsvTest, NumbersRoundTripExactly) {
  const double values[] = {0.1, 1.0 / 3.0, -1e-300, 123456789.123456789, 0.0};
  for (double v : values) {
    const std::string text = FormatNumber(v);
    EXPECT_EQ(std::stod(text), v) << text;
  }
  std::ostringstream out;
  WriteCsvHeader(out, {"a", "b"});
  WriteCsvRow(out, Eigen::Vector2d(0.5, -2.0));
  EXPECT_EQ(out.str(), "a,b\n0.5,-2\n");
}

}  // namespace
}  // namespace teleassist::core
