#include "pushlab/io/finger_table_reader.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <array>
#include <map>
#include <tuple>

#include "pushlab/io/input_error.h"

namespace pushlab {
namespace {

constexpr std::array<const char*, 5> kFingers{"th", "ff", "mf", "rf", "lf"};
constexpr std::array<const char*, 3> kRoles{"push", "spring", "other"};

// The cell, which must be one of `allowed`.
template <size_t N>
std::string one_of(const CsvTable& t, size_t row, int column,
                   const std::array<const char*, N>& allowed) {
  const std::string& cell = t.rows[row][column];
  if (std::find(allowed.begin(), allowed.end(), cell) == allowed.end()) {
    throw_at_line(t.file, t.line_numbers[row],
                  fmt::format("column '{}': expected one of {}, got '{}'",
                              t.header[column], fmt::join(allowed, " "), cell));
  }
  return cell;
}

}  // namespace

FingerPeakTable read_finger_peaks(const CsvTable& t) {
  const int session = t.require_column("session");
  const int push_id = t.require_column("push_id");
  const int finger = t.require_column("finger");
  const int role = t.require_column("role");
  const int peak = t.require_column("pdc_peak");
  const int t_peak = t.column("t_peak");
  FingerPeakTable out;
  out.file = t.file;
  // (session, push_id, finger) -> line, to name both lines of a duplicate.
  std::map<std::tuple<std::string, long long, std::string>, long> seen;
  for (size_t r = 0; r < t.rows.size(); ++r) {
    FingerPeakRow f;
    f.line = t.line_numbers[r];
    f.session = t.rows[r][session];
    f.push_id = t.integer(r, push_id);
    f.finger = one_of(t, r, finger, kFingers);
    f.role = one_of(t, r, role, kRoles);
    f.pdc_peak = t.optional_number(r, peak);
    if (t_peak >= 0) f.t_peak = t.optional_number(r, t_peak);
    const auto [it, fresh] =
        seen.emplace(std::make_tuple(f.session, f.push_id, f.finger), f.line);
    if (!fresh) {
      throw_at_line(t.file, f.line,
                    fmt::format("finger {} of session '{}' push {} is "
                                "already on line {}",
                                f.finger, f.session, f.push_id, it->second));
    }
    out.rows.push_back(std::move(f));
  }
  return out;
}

FingerPeakTable read_finger_peaks(const std::string& path) {
  return read_finger_peaks(read_csv(path));
}

}  // namespace pushlab
