#include <gtest/gtest.h>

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
  EXPECT_EQ(w.text(), "x,y,s\n0.1,,\"a,b\"\n0.333333333,0,\n");
  EXPECT_EQ(format_number(123456789012.0), "1.23456789e+11");
}

}  // namespace
}  // namespace pushlab
