// CSV parsing: values, and errors that name FILE:LINE:COL.
#include "hrimpact/data/csv.hpp"

#include <gtest/gtest.h>

#include "hrimpact/util/error.hpp"

namespace hrimpact {
namespace {

std::string ErrorOf(const std::string& text, const std::string& column = "") {
  try {
    const CsvTable t = ParseCsv(text, "m.csv");
    if (!column.empty()) t.Column(column);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(CsvTest, ParsesHeaderAndNumbers) {
  const CsvTable t = ParseCsv("# logger v2\nt, force ,disp\n0,1.5,-2e-3\n0.001,+2,3\n\n", "m.csv");
  ASSERT_EQ(t.header.size(), 3u);
  EXPECT_EQ(t.header[1], "force");
  ASSERT_EQ(t.rows(), 2u);
  EXPECT_DOUBLE_EQ(t.Column("force")[1], 2.0);
  EXPECT_DOUBLE_EQ(t.Column("disp")[0], -2e-3);
  EXPECT_EQ(t.row_line[1], 4);
}

TEST(CsvTest, NonNumericCellNamesLineAndColumn) {
  const std::string e = ErrorOf("t,force\n0,1\n0.001,abc\n", "force");
  EXPECT_EQ(e.rfind("m.csv:3:7: non-numeric cell 'abc' in column 'force'", 0), 0u) << e;
}

TEST(CsvTest, NanAndEmptyCellsAreErrors) {
  EXPECT_EQ(ErrorOf("t,force\n0,NaN\n", "force").rfind("m.csv:2:3: NaN", 0), 0u);
  EXPECT_EQ(ErrorOf("t,force\n0,1\n1, \n", "force").rfind("m.csv:3:", 0), 0u);
  EXPECT_NE(ErrorOf("t,force\n0,inf\n", "force").find("infinite"), std::string::npos);
  // A bad cell in an unused column is not an error.
  EXPECT_EQ(ErrorOf("t,force,note\n0,1,x\n", "force"), "");
}

TEST(CsvTest, StructuralErrors) {
  EXPECT_EQ(ErrorOf(""), "m.csv:1:1: empty file (expected a header row)");
  EXPECT_EQ(ErrorOf("t,force\n").rfind("m.csv:2:1: no data rows", 0), 0u);
  EXPECT_EQ(ErrorOf("t,force\n0,1,2\n").rfind("m.csv:2:5: 3 cells", 0), 0u);
  EXPECT_EQ(ErrorOf("t,t\n0,1\n").rfind("m.csv:1:3: duplicate column", 0), 0u);
  const std::string e = ErrorOf("t,force\n0,1\n", "omega");
  EXPECT_EQ(e.rfind("m.csv:1:1: missing column 'omega' (columns: t, force)", 0), 0u) << e;
}

// Decimal-comma locales write ';'-separated files with "0,25": read, not "missing column".
TEST(CsvTest, SemicolonAndDecimalCommaAreDetected) {
  const CsvTable t = ParseCsv("t;force;disp\n0;1,5;-2e-3\n0,001;2;3,25\n", "m.csv");
  EXPECT_EQ(t.delimiter, ';');
  ASSERT_EQ(t.header.size(), 3u);
  EXPECT_DOUBLE_EQ(t.Column("force")[0], 1.5);
  EXPECT_DOUBLE_EQ(t.Column("t")[1], 0.001);
  EXPECT_DOUBLE_EQ(t.Column("disp")[1], 3.25);
  const CsvTable tab = ParseCsv("t\tforce\n0\t1.5\n", "m.csv");
  EXPECT_DOUBLE_EQ(tab.Column("force")[0], 1.5);
  // Comma-separated with decimal commas: the row is too long, and the message says why.
  const std::string e = ErrorOf("t,force\n0,001,1,5\n");
  EXPECT_NE(e.find("4 cells in this row, the header has 2 (decimal commas?"), std::string::npos)
      << e;
}

}  // namespace
}  // namespace hrimpact
