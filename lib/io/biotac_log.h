#pragma once

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "pushlab/io/biotac_timeline.h"

namespace pushlab {

// The tactile log on the BioTac clock (clock_offset_s not yet applied): the
// rows a reader kept (every row, or those around the pushes, see
// BiotacReadOptions::keep) and what the times of every row say.
struct BiotacLog {
  std::string file;
  std::vector<double> t;  // seconds, strictly increasing
  // PDC per finger ("th", "ff", ...), same length as t.
  std::map<std::string, std::vector<double>> pdc;
  // Every other numeric column, carried (e.g. "ff_pac3", "th_e7"); empty
  // when the reader kept only the rows around the pushes.
  std::map<std::string, std::vector<double>> extra;
  long extra_channels = 0;  // how many other columns the log has
  bool ros_form = false;    // read from `rostopic echo -p` output
  bool mapped = false;      // columns named by session.yaml biotac.columns
  // Every row's time, kept or not; empty for a log made in memory, whose
  // statistics then come from t.
  BiotacTimeline timeline;

  using Gap = BiotacTimeline::Gap;
  // Over every row of the log (timeline, else t).
  BiotacTimeline whole() const;
  long long rows() const { return whole().rows(); }
  double median_interval() const { return whole().median_interval(); }
  std::vector<Gap> gaps() const { return whole().gaps(); }
  std::vector<std::string> interval_changes() const {
    return whole().interval_changes(file);
  }
};

// Receives the rows of a log as it streams, for what is made of the whole
// session (signals.csv, the session figure) without keeping the rows.
class BiotacRowSink {
 public:
  virtual ~BiotacRowSink() = default;
  // Before the first row: the fingers with a PDC column, in BiotacLog::pdc
  // order.
  virtual void begin(const std::vector<std::string>& fingers) = 0;
  // One row in file order, times strictly increasing, on the session clock
  // (BioTac t + clock_offset_s); pdc in begin()'s order.
  virtual void row(double t, const std::vector<double>& pdc) = 0;
  virtual void end() = 0;
};

// How a CSV-form log is read: session.yaml biotac.columns (native name ->
// the file's column or `*` pattern) and biotac.time_unit; `manifest` is the
// session.yaml that messages about these keys name.
struct BiotacReadOptions {
  std::vector<std::pair<std::string, std::string>> columns;
  std::optional<std::string> time_unit;  // s ms us ns; none: seconds
  std::string manifest = "session.yaml";
  // The rows to keep, as spans [from, to] of the session clock: none keeps
  // every row and column; spans keep the PDC of the rows inside them and of
  // the one row either side of each (so that interpolation at a span's end
  // sees its true neighbours), and no other column.
  std::optional<std::vector<std::pair<double, double>>> keep;
  double clock_offset_s = 0;  // session clock = BioTac t + this
  // Each gets every row (a CSV form's; a bad log throws after them).
  std::vector<BiotacRowSink*> sinks;
};

// Reads biotac.csv in the native (or mapped) or the ROS form, line by line.
// `ros_fingers` is the order of tactiles[k] (session.yaml biotac.fingers).
// `push_finger` must be present. A CSV-form log's problems come in one
// InputError.
BiotacLog read_biotac_log(const std::string& path,
                          const std::vector<std::string>& ros_fingers,
                          const std::string& push_finger,
                          const BiotacReadOptions& options = {});

}  // namespace pushlab
