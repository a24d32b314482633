#pragma once
/// \file Reading CSV files with a header row; every error names the file, line and column.
#include <string>
#include <string_view>
#include <vector>

namespace fuselab {

/// A CSV table held in memory: the header, and rows of cells (as text) with their line numbers.
struct CsvTable {
  std::string file;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<int> row_lines;  ///< 1-based line of each row in the file

  /// Index of a column, or -1.
  int column(std::string_view name) const;
  /// Index of a column; throws InputError(file, 1, "missing column NAME") when absent.
  int require_column(std::string_view name) const;
  /// Cell (row, col) as a finite double; throws InputError(file, line, "column NAME: ...") otherwise.
  double number(std::size_t row, int col) const;
  /// Cell as a double, or `empty_value` when the cell is empty; NaN/Inf/text throw.
  double number_or(std::size_t row, int col, double empty_value) const;
};

/// Parses CSV text (no quoting: FuseLab's files have none). Blank trailing lines are ignored; a
/// row whose cell count differs from the header's throws (a ragged row), as does a file with no header.
CsvTable parse_csv(const std::string& text, const std::string& file);
/// Reads and parses a CSV file.
CsvTable read_csv(const std::string& path);

}  // namespace fuselab
