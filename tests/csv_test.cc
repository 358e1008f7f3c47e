#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <iterator>
#include <set>

#include "pushlab/io/csv_reader.h"
#include "pushlab/io/csv_writer.h"
#include "pushlab/io/input_error.h"

namespace pushlab {
namespace {

TEST(Csv, ParsesQuotedCellsAndCommentsWithLineNumbers) {
  const CsvTable t = parse_csv(
      "# comment\na,b,c\n1,\"x,y\",3\n\n\"q\"\"q\",2,\r\n", "mem.csv");
  ASSERT_EQ(t.header, (std::vector<std::string>{"a", "b", "c"}));
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[0][1], "x,y");
  EXPECT_EQ(t.rows[1][0], "q\"q");
  EXPECT_EQ(t.line_numbers[0], 3);
  EXPECT_EQ(t.line_numbers[1], 5);
  EXPECT_DOUBLE_EQ(t.number(0, 0), 1.0);
  EXPECT_FALSE(t.optional_number(1, 2).has_value());
}

TEST(Csv, RejectsNonFiniteAndTextNamingFileLineAndColumn) {
  const CsvTable t = parse_csv("t,v\n0.0,nan\n0.1,abc\n0.2,inf\n", "f.csv");
  for (size_t row = 0; row < 3; ++row) {
    try {
      t.number(row, 1);
      FAIL() << "row " << row << " accepted";
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("f.csv:" + std::to_string(row + 2)), std::string::npos)
          << msg;
      EXPECT_NE(msg.find("'v'"), std::string::npos) << msg;
    }
  }
}

TEST(Csv, RejectsRaggedRowsAndEmptyFile) {
  EXPECT_THROW(parse_csv("a,b\n1\n", "r.csv"), InputError);
  EXPECT_THROW(parse_csv("", "e.csv"), InputError);
  EXPECT_THROW(parse_csv("a,a\n", "d.csv"), InputError);
}

TEST(Csv, WritesRoundTripNumbersAndEmptyForMissing) {
  CsvWriter w({"x", "y", "s"});
  w.cell(0.1).cell(std::optional<double>()).cell("a,b").end_row();
  w.cell(1.0 / 3.0).cell(std::optional<double>(-0.0)).cell("").end_row();
  EXPECT_EQ(w.text(), "x,y,s\n0.1,,\"a,b\"\n0.3333333333333333,0,\n");
}

// The shortest text that reads back to the same double (docs/cli.md): the
// forms below are the unique shortest decimal of each value, written by
// hand; printf's "%.9g" gave "1.58107265e+09" for the first.
TEST(Csv, FormatNumberIsTheShortestRoundTrip) {
  EXPECT_EQ(format_number(1581072654.2146), "1581072654.2146");
  EXPECT_EQ(format_number(0.1), "0.1");
  EXPECT_EQ(format_number(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(format_number(1e-300), "1e-300");
  // Plain decimals between 1e-4 and 1e15, as a ROS clock's whole seconds.
  EXPECT_EQ(format_number(1600000000.0), "1600000000");
  EXPECT_EQ(format_number(0.00025), "0.00025");
  EXPECT_EQ(format_number(0.00001), "1e-05");
  EXPECT_EQ(format_number(2e15), "2e+15");
  EXPECT_EQ(format_number(5e-324), "5e-324");  // the smallest subnormal
  EXPECT_EQ(format_number(-1.7976931348623157e308), "-1.7976931348623157e+308");
  EXPECT_EQ(format_number(8.0), "8");
  EXPECT_EQ(format_number(-3.0), "-3");
  EXPECT_EQ(format_number(123456789012.0), "123456789012");
  EXPECT_EQ(format_number(1e22), "1e+22");
  // -0 is written as 0 (no "-0" in a table); it reads back equal to -0.
  EXPECT_EQ(format_number(-0.0), "0");
  EXPECT_EQ(format_number(std::nan("")), "");
  EXPECT_EQ(format_number(-HUGE_VAL), "");
}

TEST(Csv, FormatNumberReadsBackToTheSameDouble) {
  // Neighbours of an epoch time differ in the 7th decimal: each keeps its own.
  const double epoch = 1581072654.2146;
  const double values[] = {epoch,
                           std::nextafter(epoch, 2e9),
                           std::nextafter(epoch, 0.0),
                           1581072654.2146 + 1.0 / 30,
                           1.0 / 3.0,
                           -2.0 / 7.0,
                           6.02214076e23,
                           2.2250738585072014e-308,
                           0.02 * 79053632710.0};
  std::set<std::string> texts;
  for (double v : values) {
    const std::string text = format_number(v);
    EXPECT_EQ(std::strtod(text.c_str(), nullptr), v) << text;
    const CsvTable t = parse_csv("x\n" + text + "\n", "mem.csv");
    EXPECT_EQ(t.number(0, 0), v) << text;
    texts.insert(text);
  }
  EXPECT_EQ(texts.size(), std::size(values));
}

}  // namespace
}  // namespace pushlab
