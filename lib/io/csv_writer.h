#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace pushlab {

// The shortest text that reads back to the same double (std::to_chars): times
// since 1970 (~1.6e9 s) keep their microseconds, 0.1 stays "0.1", integers
// have no decimal point; the same value always gives the same bytes. -0 is
// written "0", NaN and infinities as an empty field.
std::string format_number(double value);
// Empty for a missing value: missing data never becomes zero.
std::string format_number(const std::optional<double>& value);
// Quotes a cell when it holds a separator, a quote or a line break.
std::string csv_escape(const std::string& cell);

// Builds CSV text in memory; written to disk in one piece by the caller.
class CsvWriter {
 public:
  explicit CsvWriter(const std::vector<std::string>& header);

  CsvWriter& cell(const std::string& text);
  CsvWriter& cell(double value);
  CsvWriter& cell(const std::optional<double>& value);
  CsvWriter& cell(long long value);
  CsvWriter& cell(int value) { return cell(static_cast<long long>(value)); }
  void end_row();

  const std::string& text() const { return text_; }
  // The text so far, which the writer then forgets (a table written in
  // pieces); rows go on as before.
  std::string take_text() { return std::exchange(text_, {}); }

 private:
  void separator();
  std::string text_;
  size_t columns_ = 0;
  size_t in_row_ = 0;
};

}  // namespace pushlab
