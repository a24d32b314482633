#include "core/csv.h"

#include <cassert>
#include <cmath>

#include "core/error.h"
#include "core/files.h"
#include "core/format.h"

namespace fuselab {
namespace {

void split(std::string_view line, std::vector<std::string>& out) {
  out.clear();
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) {
      out.emplace_back(line.substr(start));
      return;
    }
    out.emplace_back(line.substr(start, comma - start));
    start = comma + 1;
  }
}

}  // namespace

int CsvTable::column(std::string_view name) const {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return static_cast<int>(i);
  return -1;
}

int CsvTable::require_column(std::string_view name) const {
  const int c = column(name);
  if (c < 0) throw InputError(file, 1, "missing column '" + std::string(name) + "'");
  return c;
}

double CsvTable::number(std::size_t row, int col) const {
  const std::string& cell = rows[row][static_cast<std::size_t>(col)];
  double v;
  if (!parse_double_any(cell, v))
    throw InputError(file, row_lines[row], "column " + header[col] + ": expected a number, got '" + cell + "'");
  if (!std::isfinite(v))
    throw InputError(file, row_lines[row], "column " + header[col] + ": " + cell + " is not a finite number");
  return v;
}

double CsvTable::number_or(std::size_t row, int col, double empty_value) const {
  const std::string& cell = rows[row][static_cast<std::size_t>(col)];
  if (cell.empty()) return empty_value;
  return number(row, col);
}

CsvTable parse_csv(const std::string& text, const std::string& file) {
  CsvTable t;
  t.file = file;
  std::size_t pos = 0;
  int line_no = 0;
  std::vector<std::string> cells;
  while (pos < text.size()) {
    std::size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) nl = text.size();
    std::string_view line(text.data() + pos, nl - pos);
    pos = nl + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.empty()) continue;
    split(line, cells);
    if (t.header.empty() && line_no >= 1 && t.rows.empty()) {
      t.header = cells;
      for (const auto& h : t.header)
        if (h.empty()) throw InputError(file, line_no, "header has an empty column name");
      continue;
    }
    if (cells.size() != t.header.size())
      throw InputError(file, line_no, "ragged row: " + std::to_string(cells.size()) + " cells, header has " +
                                          std::to_string(t.header.size()));
    t.rows.push_back(cells);
    t.row_lines.push_back(line_no);
  }
  if (t.header.empty()) throw InputError(file, 0, "empty file: expected a header row");
  return t;
}

CsvTable read_csv(const std::string& path) { return parse_csv(read_file(path), path); }

CsvWriter::CsvWriter(const std::vector<std::string>& header) : columns_(header.size()) {
  for (const std::string& h : header) text(h);
  end_row();
  rows_ = 0;
}

CsvWriter::CsvWriter(std::initializer_list<const char*> header) : columns_(header.size()) {
  for (const char* h : header) text(h);
  end_row();
  rows_ = 0;
}

void CsvWriter::separate() {
  if (cells_++ > 0) text_ += ',';
}

CsvWriter& CsvWriter::cell(double v) {
  separate();
  append_double(text_, v);
  return *this;
}

CsvWriter& CsvWriter::cell(long long v) {
  separate();
  text_ += std::to_string(v);
  return *this;
}

CsvWriter& CsvWriter::cell(std::uint64_t v) {
  separate();
  text_ += std::to_string(v);
  return *this;
}

CsvWriter& CsvWriter::text(std::string_view v) {
  separate();
  text_ += v;
  return *this;
}

void CsvWriter::end_row() {
  assert(cells_ == columns_);
  text_ += '\n';
  cells_ = 0;
  ++rows_;
}

void CsvWriter::write(const std::filesystem::path& path) const { write_file_atomic(path, text_); }

}  // namespace fuselab
