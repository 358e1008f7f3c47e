#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "pushlab/io/csv_reader.h"
#include "pushlab/io/extract_series.h"
#include "pushlab/io/input_error.h"
#include "pushlab/io/session_manifest.h"

namespace pushlab {
namespace {

const std::vector<std::string> kAttitude{"yaw_deg", "pitch_deg", "roll_deg"};

// The channels after the `first` time column(s).
SeriesChannels read_channels(const CsvTable& t, size_t first) {
  SeriesChannels c;
  size_t column = first;
  for (const std::string& finger : finger_names()) {
    if (column < t.header.size() && t.header[column] == finger + "_pdc") {
      c.names.push_back(t.header[column++]);
      c.fingers.push_back(finger);
    }
  }
  if (c.fingers.empty()) {
    throw_in_file(t.file,
                  "expected one <finger>_pdc column or more (th ff mf rf lf, "
                  "in that order) after the time column");
  }
  c.attitude = c.names.size();
  for (const std::string& name : kAttitude) {
    if (column >= t.header.size() || t.header[column] != name) {
      throw_in_file(t.file,
                    fmt::format("expected column '{}' at position {} of the "
                                "header, got '{}'",
                                name, column + 1,
                                column < t.header.size() ? t.header[column]
                                                         : std::string()));
    }
    c.names.push_back(t.header[column++]);
  }
  if (column != t.header.size()) {
    throw_in_file(t.file, fmt::format("unexpected column '{}' after roll_deg",
                                      t.header[column]));
  }
  return c;
}

// The grid index of a time that must lie on the 50 Hz grid.
long grid_index(const CsvTable& t, size_t row, int column) {
  const double time = t.number(row, column);
  const double k = std::round(time * kSeriesRate);
  if (std::fabs(time * kSeriesRate - k) > 1e-3) {  // 20 us
    throw_at_line(t.file, t.line_numbers[row],
                  fmt::format("column '{}': expected a time on the 50 Hz grid "
                              "(a multiple of 0.02 s), got '{}'",
                              t.header[column], t.rows[row][column]));
  }
  return static_cast<long>(k);
}

void append_row(const CsvTable& t, size_t row, size_t first, long k,
                GridSeries& series) {
  if (!series.grid.empty() && k != series.grid.back() + 1) {
    throw_at_line(
        t.file, t.line_numbers[row],
        fmt::format("column '{}': expected {} (the next instant "
                    "of the 50 Hz grid), got '{}'",
                    t.header[first - 1],
                    static_cast<double>(series.grid.back() + 1) / kSeriesRate,
                    t.rows[row][first - 1]));
  }
  series.grid.push_back(k);
  for (size_t c = first; c < t.header.size(); ++c)
    series.values[c - first].push_back(
        t.optional_number(row, static_cast<int>(c)));
}

}  // namespace

const PushCurves* PushSeriesTable::find(long long push_id) const {
  for (const PushCurves& p : pushes) {
    if (p.push_id == push_id) return &p;
  }
  return nullptr;
}

PushSeriesTable read_push_series(const std::string& path) {
  const CsvTable t = read_csv(path);
  if (t.header.size() < 2 || t.header[0] != "push_id" ||
      t.header[1] != "t_rel") {
    throw_in_file(path, "expected the header to begin with push_id,t_rel");
  }
  PushSeriesTable out;
  out.file = path;
  out.channels = read_channels(t, 2);
  std::set<long long> seen;
  for (size_t r = 0; r < t.rows.size(); ++r) {
    const long long id = t.integer(r, 0);
    if (out.pushes.empty() || out.pushes.back().push_id != id) {
      if (!seen.insert(id).second) {
        throw_at_line(path, t.line_numbers[r],
                      fmt::format("push_id {} again after other pushes; "
                                  "expected each push's rows together",
                                  id));
      }
      out.pushes.push_back({id, {}});
      out.pushes.back().series.values.resize(out.channels.names.size());
    }
    append_row(t, r, 2, grid_index(t, r, 1), out.pushes.back().series);
  }
  return out;
}

SignalTable read_signal_table(const std::string& path) {
  const CsvTable t = read_csv(path);
  if (t.header.empty() || t.header[0] != "t") {
    throw_in_file(path, "expected the header to begin with t");
  }
  SignalTable out;
  out.file = path;
  out.channels = read_channels(t, 1);
  out.series.values.resize(out.channels.names.size());
  for (size_t r = 0; r < t.rows.size(); ++r)
    append_row(t, r, 1, grid_index(t, r, 0), out.series);
  return out;
}

}  // namespace pushlab
