#include "pushlab/io/csv_writer.h"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <stdexcept>

namespace pushlab {

std::string format_number(double value) {
  if (!std::isfinite(value)) return "";
  if (value == 0.0) return "0";  // no "-0"
  // Plain decimals where they stay short (times since 1970 as 1600000000,
  // not 1.6e+09), exponents only for the very large and very small; both
  // are the shortest digits that round-trip. 17 significant digits, a sign,
  // a point and up to 4 leading zeros (or "e-308") fit in 32 characters.
  char buffer[32];
  const double magnitude = std::fabs(value);
  const auto [end, error] =
      magnitude >= 1e-4 && magnitude < 1e15
          ? std::to_chars(buffer, buffer + sizeof buffer, value,
                          std::chars_format::fixed)
          : std::to_chars(buffer, buffer + sizeof buffer, value);
  if (error != std::errc()) throw std::logic_error("format_number: overflow");
  return std::string(buffer, end);
}

std::string format_number(const std::optional<double>& value) {
  return value ? format_number(*value) : std::string();
}

std::string csv_escape(const std::string& cell) {
  if (cell.find_first_of(",\"\r\n") == std::string::npos) return cell;
  std::string out = "\"";
  for (char c : cell) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
  return out;
}

CsvWriter::CsvWriter(const std::vector<std::string>& header)
    : columns_(header.size()) {
  for (const auto& name : header) cell(name);
  end_row();
}

void CsvWriter::separator() {
  if (in_row_ > 0) text_ += ',';
  ++in_row_;
}

CsvWriter& CsvWriter::cell(const std::string& text) {
  separator();
  text_ += csv_escape(text);
  return *this;
}

CsvWriter& CsvWriter::cell(double value) {
  separator();
  text_ += format_number(value);
  return *this;
}

CsvWriter& CsvWriter::cell(const std::optional<double>& value) {
  separator();
  text_ += format_number(value);
  return *this;
}

CsvWriter& CsvWriter::cell(long long value) {
  separator();
  text_ += std::to_string(value);
  return *this;
}

void CsvWriter::end_row() {
  if (in_row_ != columns_) {
    throw std::logic_error(
        fmt::format("CSV row has {} cells, header has {}", in_row_, columns_));
  }
  text_ += '\n';
  in_row_ = 0;
}

}  // namespace pushlab
