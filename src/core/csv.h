#pragma once
/// \file Reading CSV files with a header row (every error names the file, line and column), and
/// writing them (CsvWriter: every CSV file FuseLab writes goes through it).
#include <cstddef>
#include <filesystem>
#include <initializer_list>
#include <string>
#include <cstdint>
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

/// Builds CSV text: a header row from column names, then rows of cells, each row ended by
/// end_row(). Numbers are written by format_double (shortest round-trip form), so reading a file
/// back gives the same doubles; text cells are written as they are (no quoting: FuseLab's cells hold
/// no comma, quote or line break). Cells are appended to one buffer, so writing a long recording
/// costs no allocation beyond the buffer's growth.
class CsvWriter {
 public:
  explicit CsvWriter(const std::vector<std::string>& header);
  CsvWriter(std::initializer_list<const char*> header);
  /// Reserves room for about `bytes` more characters.
  void reserve(std::size_t bytes) { text_.reserve(text_.size() + bytes); }
  /// A number (format_double).
  CsvWriter& cell(double v);
  /// An integer in decimal.
  CsvWriter& cell(long long v);
  CsvWriter& cell(int v) { return cell(static_cast<long long>(v)); }
  CsvWriter& cell(std::uint64_t v);
  /// A flag: "1" or "0".
  CsvWriter& cell(bool v) { return text(v ? "1" : "0"); }
  CsvWriter& cell(const char*) = delete;  ///< text is text(), not a flag
  /// Text as it is.
  CsvWriter& text(std::string_view v);
  /// An empty cell.
  CsvWriter& empty() { return text({}); }
  /// Ends the row (asserts that it has one cell per column).
  void end_row();
  std::size_t columns() const { return columns_; }
  /// Rows ended so far.
  std::size_t rows() const { return rows_; }
  /// The header and the rows so far.
  const std::string& str() const { return text_; }
  /// Writes the text whole (temporary file, then rename); throws RunError on I/O failure.
  void write(const std::filesystem::path& path) const;

 private:
  void separate();
  std::string text_;
  std::size_t columns_ = 0;
  std::size_t cells_ = 0;  ///< cells in the current row
  std::size_t rows_ = 0;
};

}  // namespace fuselab
