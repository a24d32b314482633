// parse_csv / read_csv (core/csv.h): the header and rows with their file lines; every error is an
// InputError at the file and line of the offending row (ragged rows, non-numbers, non-finite numbers)
// or line 1 for a missing column.
#include "core/csv.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/files.h"
#include "support/expect_input_error.h"

namespace fuselab {
namespace {

using Cells = std::vector<std::string>;

TEST(Csv, HeaderRowsAndTheirLines) {
  const CsvTable t = parse_csv("t_s,x_m,name\n0,1.5,a\n0.1,-2,b\n", "t.csv");
  EXPECT_EQ(t.file, "t.csv");
  EXPECT_EQ(t.header, (Cells{"t_s", "x_m", "name"}));
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[0], (Cells{"0", "1.5", "a"}));
  EXPECT_EQ(t.rows[1], (Cells{"0.1", "-2", "b"}));
  EXPECT_EQ(t.row_lines, (std::vector<int>{2, 3}));
  EXPECT_EQ(t.column("x_m"), 1);
  EXPECT_EQ(t.column("y_m"), -1);
  EXPECT_EQ(t.require_column("name"), 2);
  EXPECT_EQ(t.number(1, t.require_column("x_m")), -2.0);
  EXPECT_EQ(t.number(0, 0), 0.0);
}

TEST(Csv, BlankLinesAreSkippedButCountedAndTrailingOnesIgnored) {
  const CsvTable t = parse_csv("a,b\n\n1,2\n\n3,4\n\n\n\n", "t.csv");
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.row_lines, (std::vector<int>{3, 5}));
  // no final newline, Windows line ends, empty cells
  const CsvTable w = parse_csv("a,b\r\n1,\r\n,4", "w.csv");
  ASSERT_EQ(w.rows.size(), 2u);
  EXPECT_EQ(w.rows[0], (Cells{"1", ""}));
  EXPECT_EQ(w.rows[1], (Cells{"", "4"}));
  EXPECT_EQ(w.row_lines, (std::vector<int>{2, 3}));
  EXPECT_EQ(w.number_or(0, 1, -1.0), -1.0);
  EXPECT_EQ(w.number_or(1, 1, -1.0), 4.0);
  // a header alone is a table without rows
  EXPECT_TRUE(parse_csv("a,b\n", "h.csv").rows.empty());
}

TEST(Csv, RaggedRowNamesItsLine) {
  EXPECT_INPUT_ERROR(parse_csv("a,b\n1,2\n3\n", "r.csv"), "r.csv", 3, "ragged row: 1 cells, header has 2");
  EXPECT_INPUT_ERROR(parse_csv("a,b\n\n\n1,2,3\n", "r.csv"), "r.csv", 4, "ragged row: 3 cells, header has 2");
  EXPECT_INPUT_ERROR(parse_csv("a,b\n1,2\n1,2,\n", "r.csv"), "r.csv", 3, "ragged row: 3 cells");  // trailing comma
}

TEST(Csv, MissingColumnIsLineOne) {
  const CsvTable t = parse_csv("a,b\n1,2\n", "m.csv");
  EXPECT_INPUT_ERROR(t.require_column("c"), "m.csv", 1, "missing column 'c'");
  EXPECT_INPUT_ERROR(t.require_column("A"), "m.csv", 1, "missing column 'A'");  // names are case-sensitive
}

TEST(Csv, BadNumbersNameFileLineAndColumn) {
  const CsvTable t = parse_csv("x,y\n1,2\n\nnan,inf\n-inf,abc\n1e999,\n", "n.csv");
  ASSERT_EQ(t.row_lines, (std::vector<int>{2, 4, 5, 6}));
  EXPECT_INPUT_ERROR(t.number(1, 0), "n.csv", 4, "column x: nan is not a finite number");
  EXPECT_INPUT_ERROR(t.number(1, 1), "n.csv", 4, "column y: inf is not a finite number");
  EXPECT_INPUT_ERROR(t.number(2, 0), "n.csv", 5, "column x: -inf is not a finite number");
  EXPECT_INPUT_ERROR(t.number(2, 1), "n.csv", 5, "column y: expected a number, got 'abc'");
  EXPECT_INPUT_ERROR(t.number(3, 0), "n.csv", 6, "column x: expected a number, got '1e999'");  // out of range
  EXPECT_INPUT_ERROR(t.number(3, 1), "n.csv", 6, "column y: expected a number, got ''");
  EXPECT_INPUT_ERROR(t.number_or(1, 0, 0.0), "n.csv", 4, "not a finite number");  // only empty means "absent"
  EXPECT_EQ(t.number_or(3, 1, 9.5), 9.5);
  try {
    t.number(1, 0);
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "n.csv:4: column x: nan is not a finite number");
  }
}

TEST(Csv, HeaderErrors) {
  EXPECT_INPUT_ERROR(parse_csv("", "e.csv"), "e.csv", 0, "empty file: expected a header row");
  EXPECT_INPUT_ERROR(parse_csv("\n\r\n\n", "e.csv"), "e.csv", 0, "empty file");
  EXPECT_INPUT_ERROR(parse_csv("a,,b\n1,2,3\n", "e.csv"), "e.csv", 1, "header has an empty column name");
  EXPECT_INPUT_ERROR(parse_csv("\n\na,b,\n", "e.csv"), "e.csv", 3, "header has an empty column name");
}

TEST(Csv, ReadCsvNamesThePath) {
  const std::filesystem::path p =
      std::filesystem::temp_directory_path() / ("fuselab_csv_test_" + std::to_string(::getpid()) + ".csv");
  write_file_atomic(p, "a,b\n1,2\n3\n");
  EXPECT_INPUT_ERROR(read_csv(p.string()), p.string(), 3, "ragged row");
  write_file_atomic(p, "a,b\n1,2\n");
  const CsvTable t = read_csv(p.string());
  EXPECT_EQ(t.file, p.string());
  EXPECT_EQ(t.number(0, 1), 2.0);
  std::filesystem::remove(p);
  EXPECT_INPUT_ERROR(read_csv(p.string()), p.string(), 0, "cannot read file");
}

}  // namespace
}  // namespace fuselab
