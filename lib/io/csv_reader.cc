#include "pushlab/io/csv_reader.h"

#include <fmt/format.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "pushlab/io/input_error.h"

namespace pushlab {
namespace {

// Splits one record starting at `pos`; advances `pos` past its line end and
// counts the physical lines it spans (quoted cells may hold newlines).
// Far more columns than any log has (a ROS BioTac log has ~230): a line of
// millions of cells is damage, refused before it takes the memory.
constexpr size_t kMaxCells = 100000;

std::vector<std::string> split_record(const std::string& text, size_t& pos,
                                      long& line, const std::string& file) {
  std::vector<std::string> cells;
  std::string cell;
  bool quoted = false;
  const long start_line = line;
  while (pos < text.size()) {
    const char c = text[pos];
    if (quoted) {
      if (c == '"') {
        if (pos + 1 < text.size() && text[pos + 1] == '"') {
          cell += '"';
          pos += 2;
          continue;
        }
        quoted = false;
        ++pos;
        continue;
      }
      if (c == '\n') ++line;
      cell += c;
      ++pos;
      continue;
    }
    if (c == '"' && cell.empty()) {
      quoted = true;
      ++pos;
    } else if (c == ',') {
      cells.push_back(std::move(cell));
      cell.clear();
      ++pos;
      if (cells.size() >= kMaxCells) {
        throw_at_line(file, start_line,
                      fmt::format("more than {} cells in one row; expected a "
                                  "CSV table of at most {} columns",
                                  kMaxCells, kMaxCells));
      }
    } else if (c == '\r' && pos + 1 < text.size() && text[pos + 1] == '\n') {
      pos += 2;
      ++line;
      cells.push_back(std::move(cell));
      return cells;
    } else if (c == '\n') {
      ++pos;
      ++line;
      cells.push_back(std::move(cell));
      return cells;
    } else {
      cell += c;
      ++pos;
    }
  }
  if (quoted) throw_at_line(file, start_line, "unterminated quoted cell");
  cells.push_back(std::move(cell));
  ++line;
  return cells;
}

std::string trim(const std::string& s) {
  size_t b = 0, e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\t')) ++b;
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t')) --e;
  return s.substr(b, e - b);
}

}  // namespace

std::optional<double> parse_finite_double(const std::string& raw) {
  const std::string text = trim(raw);
  if (text.empty()) return std::nullopt;
  double value = 0;
  const char* begin = text.data();
  const char* end = begin + text.size();
  if (*begin == '+') ++begin;
  auto [ptr, ec] = std::from_chars(begin, end, value);
  if (ec != std::errc() || ptr != end || !std::isfinite(value)) {
    return std::nullopt;
  }
  return value;
}

int CsvTable::column(const std::string& name) const {
  for (size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return static_cast<int>(i);
  }
  return -1;
}

int CsvTable::require_column(const std::string& name) const {
  const int c = column(name);
  if (c < 0) {
    throw_at_line(file, header_line,
                  fmt::format("missing required column '{}'", name));
  }
  return c;
}

double CsvTable::number(size_t row, int col) const {
  const std::string& cell = rows.at(row).at(col);
  const auto value = parse_finite_double(cell);
  if (!value) {
    throw_at_line(file, line_numbers.at(row),
                  fmt::format("column '{}': expected a finite number, got '{}'",
                              header.at(col), cell));
  }
  return *value;
}

std::optional<double> CsvTable::optional_number(size_t row, int col) const {
  if (trim(rows.at(row).at(col)).empty()) return std::nullopt;
  return number(row, col);
}

long long CsvTable::integer(size_t row, int col) const {
  const double value = number(row, col);
  if (value != std::floor(value) || std::fabs(value) > 9.0e15) {
    throw_at_line(file, line_numbers.at(row),
                  fmt::format("column '{}': expected an integer, got '{}'",
                              header.at(col), rows.at(row).at(col)));
  }
  return static_cast<long long>(value);
}

CsvTable parse_csv(const std::string& text, const std::string& file,
                   const CsvReadOptions& options) {
  CsvTable table;
  table.file = file;
  size_t pos = 0;
  long line = 1;
  bool have_header = false;
  // A UTF-8 byte order mark is tolerated (spreadsheets write one).
  if (text.compare(0, 3, "\xEF\xBB\xBF") == 0) pos = 3;
  while (pos < text.size()) {
    const long record_line = line;
    if (options.allow_comments && text[pos] == '#') {
      const size_t eol = text.find('\n', pos);
      pos = eol == std::string::npos ? text.size() : eol + 1;
      ++line;
      continue;
    }
    std::vector<std::string> cells = split_record(text, pos, line, file);
    if (cells.size() == 1 && trim(cells[0]).empty()) continue;  // blank line
    if (!have_header) {
      for (auto& c : cells) c = trim(c);
      table.header_line = record_line;
      for (size_t i = 0; options.check_shape && i < cells.size(); ++i) {
        if (cells[i].empty()) {
          throw_at_line(file, record_line,
                        fmt::format("header column {} has no name", i + 1));
        }
        for (size_t j = 0; j < i; ++j) {
          if (cells[j] == cells[i]) {
            throw_at_line(file, record_line,
                          fmt::format("duplicate column '{}'", cells[i]));
          }
        }
      }
      table.header = std::move(cells);
      have_header = true;
      continue;
    }
    if (options.check_shape && cells.size() != table.header.size()) {
      throw_at_line(file, record_line,
                    fmt::format("expected {} cells as in the header, got {}{}",
                                table.header.size(), cells.size(),
                                cells.size() < table.header.size()
                                    ? ": a row cut off, or a missing value?"
                                    : ": a stray separator?"));
    }
    table.rows.push_back(std::move(cells));
    table.line_numbers.push_back(record_line);
  }
  if (!have_header) throw_in_file(file, "empty file: expected a header line");
  return table;
}

CsvTable read_csv(const std::string& path, const CsvReadOptions& options) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw_in_file(path,
                  "a directory, not a file: expected a CSV table (e.g. the "
                  "pushes.csv in pushlab extract's output directory)");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw_in_file(path, "cannot open file");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw_in_file(path, "read error");
  return parse_csv(buffer.str(), path, options);
}

}  // namespace pushlab
