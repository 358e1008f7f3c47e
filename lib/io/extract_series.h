#pragma once

#include <optional>
#include <string>
#include <vector>

namespace pushlab {

// extract's series.csv (each push's course, t_rel from its t_start) and
// signals.csv (the whole session, t on the session clock): channels on a
// 50 Hz grid (docs/cli.md "pushlab extract"), an empty cell a missing value.
inline constexpr double kSeriesRate = 50.0;  // Hz

// The channels, in file order: `<finger>_pdc` for each finger the log has
// (th ff mf rf lf order), then yaw_deg, pitch_deg, roll_deg.
struct SeriesChannels {
  std::vector<std::string> names;
  std::vector<std::string> fingers;  // the finger of each *_pdc channel
  size_t attitude = 0;  // index of yaw_deg; pitch and roll follow it
};

// One stretch of the grid: instant k is at t = grid[k] / 50 s, grid strictly
// increasing by one; values[channel][k].
struct GridSeries {
  std::vector<long> grid;
  std::vector<std::vector<std::optional<double>>> values;
  double time(size_t k) const {
    return static_cast<double>(grid[k]) / kSeriesRate;
  }
};

struct PushCurves {
  long long push_id = 0;
  GridSeries series;  // t_rel
};

struct PushSeriesTable {
  std::string file;
  SeriesChannels channels;
  std::vector<PushCurves> pushes;  // file order
  const PushCurves* find(long long push_id) const;
};

struct SignalTable {
  std::string file;
  SeriesChannels channels;
  GridSeries series;  // session clock
};

// Strict readers: the header must be the time column(s) then the channels
// above; times on the 50 Hz grid without gaps, each push's rows together.
// Throws InputError naming the file, line and column otherwise.
PushSeriesTable read_push_series(const std::string& path);
SignalTable read_signal_table(const std::string& path);

}  // namespace pushlab
