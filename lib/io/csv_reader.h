#pragma once

#include <istream>
#include <optional>
#include <string>
#include <vector>

namespace pushlab {

// A CSV file read strictly: every row has as many cells as the header, and
// each row remembers its line number so that errors can name it.
struct CsvTable {
  std::string file;  // path as given, for messages
  std::vector<std::string> header;
  long header_line = 1;  // comment lines may come before it
  std::vector<std::vector<std::string>> rows;
  std::vector<long> line_numbers;  // 1-based line of each row

  // Index of a column by name, or -1.
  int column(const std::string& name) const;
  // Index of a required column; throws InputError naming the file otherwise.
  int require_column(const std::string& name) const;

  // The cell as a finite number; throws InputError naming file, line and
  // column for an empty cell, text, nan or inf.
  double number(size_t row, int column) const;
  // An empty cell is a missing value; anything else must be a finite number.
  std::optional<double> optional_number(size_t row, int column) const;
  // An integer-valued cell (e.g. push_id).
  long long integer(size_t row, int column) const;
};

struct CsvReadOptions {
  bool allow_comments = true;  // lines starting with '#' are skipped
  // Off: header cells may be empty or repeat and rows may have any number of
  // cells; the caller checks the shape (and may report all its problems).
  bool check_shape = true;
};

// Reads and splits a CSV file (RFC 4180 quoting, LF or CRLF). Throws
// InputError for a missing or empty file, a header-only file is allowed.
CsvTable read_csv(const std::string& path, const CsvReadOptions& options = {});
// The same from text already in memory; `file` names it in messages.
CsvTable parse_csv(const std::string& text, const std::string& file,
                   const CsvReadOptions& options = {});

// The records of a CSV stream one at a time, by parse_csv's rules (comment
// and blank lines skipped, a UTF-8 byte order mark dropped), holding only the
// stretch of the stream being split: a log of any length reads in flat memory.
class CsvRecordStream {
 public:
  CsvRecordStream(std::istream& in, std::string file,
                  bool allow_comments = true);
  // The next record's cells and its first line; false at the end. Throws
  // InputError for an unterminated quoted cell or a row of too many cells.
  bool next(std::vector<std::string>& cells, long& line);

 private:
  bool fill();
  std::istream& in_;
  std::string file_;
  bool allow_comments_;
  std::string buffer_;
  size_t pos_ = 0;
  long line_ = 1;
  bool eof_ = false;
  bool started_ = false;
};

// A header record's cells, trimmed; with `check`, InputError for an empty or
// repeated name (naming `file` and `line`).
std::vector<std::string> csv_header(std::vector<std::string> cells,
                                    const std::string& file, long line,
                                    bool check);

// Strict number parsing shared by the readers: the whole string must be a
// finite decimal number.
std::optional<double> parse_finite_double(const std::string& text);

}  // namespace pushlab
