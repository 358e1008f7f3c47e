#include "pushlab/io/csv_reader.h"

#include <fmt/format.h>

#include <algorithm>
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
// counts the physical lines it spans (quoted cells may hold newlines). When
// `text` ends inside the record and more text may follow (`complete` false),
// returns false and leaves `pos` and `line` as they were.
// Far more columns than any log has (a ROS BioTac log has ~230): a line of
// millions of cells is damage, refused before it takes the memory.
constexpr size_t kMaxCells = 100000;

bool split_record(const std::string& text, size_t& pos, long& line,
                  const std::string& file, bool complete,
                  std::vector<std::string>& cells) {
  cells.clear();
  std::string cell;
  bool quoted = false;
  const long start_line = line;
  size_t at = pos;
  long lines = line;
  while (at < text.size()) {
    const char c = text[at];
    if (quoted) {
      if (c == '"') {
        if (at + 1 < text.size() && text[at + 1] == '"') {
          cell += '"';
          at += 2;
          continue;
        }
        if (at + 1 == text.size() && !complete) return false;
        quoted = false;
        ++at;
        continue;
      }
      if (c == '\n') ++lines;
      cell += c;
      ++at;
      continue;
    }
    if (c == '"' && cell.empty()) {
      quoted = true;
      ++at;
    } else if (c == ',') {
      cells.push_back(std::move(cell));
      cell.clear();
      ++at;
      if (cells.size() >= kMaxCells) {
        throw_at_line(file, start_line,
                      fmt::format("more than {} cells in one row; expected a "
                                  "CSV table of at most {} columns",
                                  kMaxCells, kMaxCells));
      }
    } else if (c == '\r' && at + 1 == text.size() && !complete) {
      return false;  // a CRLF cut between the two
    } else if (c == '\r' && at + 1 < text.size() && text[at + 1] == '\n') {
      pos = at + 2;
      line = lines + 1;
      cells.push_back(std::move(cell));
      return true;
    } else if (c == '\n') {
      pos = at + 1;
      line = lines + 1;
      cells.push_back(std::move(cell));
      return true;
    } else {
      cell += c;
      ++at;
    }
  }
  if (!complete) return false;
  if (quoted) throw_at_line(file, start_line, "unterminated quoted cell");
  cells.push_back(std::move(cell));
  pos = at;
  line = lines + 1;
  return true;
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

CsvRecordStream::CsvRecordStream(std::istream& in, std::string file,
                                 bool allow_comments)
    : in_(in), file_(std::move(file)), allow_comments_(allow_comments) {}

// Drops what was read and appends at least as much as is held: a record far
// longer than one chunk is then re-split a logarithmic number of times.
bool CsvRecordStream::fill() {
  if (eof_) return false;
  buffer_.erase(0, pos_);
  pos_ = 0;
  constexpr size_t kChunk = 1 << 20;
  const size_t want = std::max(kChunk, buffer_.size());
  const size_t had = buffer_.size();
  buffer_.resize(had + want);
  in_.read(buffer_.data() + had, static_cast<std::streamsize>(want));
  const auto got = static_cast<size_t>(in_.gcount());
  buffer_.resize(had + got);
  if (in_.bad()) throw_in_file(file_, "read error");
  if (got == 0) eof_ = true;
  return got > 0;
}

bool CsvRecordStream::next(std::vector<std::string>& cells, long& line) {
  if (!started_) {
    started_ = true;
    while (buffer_.size() < 3 && fill()) {
    }
    // A UTF-8 byte order mark is tolerated (spreadsheets write one).
    if (buffer_.compare(0, 3, "\xEF\xBB\xBF") == 0) pos_ = 3;
  }
  for (;;) {
    if (pos_ >= buffer_.size() && !fill()) return false;
    const long record_line = line_;
    if (allow_comments_ && buffer_[pos_] == '#') {
      size_t eol = buffer_.find('\n', pos_);
      while (eol == std::string::npos && fill()) eol = buffer_.find('\n', pos_);
      pos_ = eol == std::string::npos ? buffer_.size() : eol + 1;
      ++line_;
      continue;
    }
    while (!split_record(buffer_, pos_, line_, file_, eof_, cells)) fill();
    if (cells.size() == 1 && trim(cells[0]).empty()) continue;  // blank line
    line = record_line;
    return true;
  }
}

CsvTable parse_csv(const std::string& text, const std::string& file,
                   const CsvReadOptions& options) {
  std::istringstream in(text);
  CsvRecordStream records(in, file, options.allow_comments);
  CsvTable table;
  table.file = file;
  std::vector<std::string> cells;
  long record_line = 0;
  if (!records.next(cells, record_line)) {
    throw_in_file(file, "empty file: expected a header line");
  }
  table.header_line = record_line;
  table.header = csv_header(cells, file, record_line, options.check_shape);
  while (records.next(cells, record_line)) {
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
  return table;
}

std::vector<std::string> csv_header(std::vector<std::string> cells,
                                    const std::string& file, long line,
                                    bool check) {
  for (auto& c : cells) c = trim(c);
  for (size_t i = 0; check && i < cells.size(); ++i) {
    if (cells[i].empty()) {
      throw_at_line(file, line,
                    fmt::format("header column {} has no name", i + 1));
    }
    for (size_t j = 0; j < i; ++j) {
      if (cells[j] == cells[i]) {
        throw_at_line(file, line,
                      fmt::format("duplicate column '{}'", cells[i]));
      }
    }
  }
  return cells;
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
