#pragma once

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace pushlab {

// The tactile log on the BioTac clock (clock_offset_s not yet applied).
struct BiotacLog {
  std::string file;
  std::vector<double> t;  // seconds, strictly increasing
  // PDC per finger ("th", "ff", ...), same length as t.
  std::map<std::string, std::vector<double>> pdc;
  // Every other numeric column, carried (e.g. "ff_pac3", "th_e7").
  std::map<std::string, std::vector<double>> extra;
  bool ros_form = false;  // read from `rostopic echo -p` output
  bool mapped = false;    // columns named by session.yaml biotac.columns

  double median_interval() const;
  // Gaps: intervals longer than `factor` x the median interval.
  struct Gap {
    double t_from;
    double t_to;
  };
  std::vector<Gap> gaps(double min_gap_s = 0.1) const;
  // Warnings where the sampling rate changes (a block of 50 intervals whose
  // median is 1.5x or more that of the block before), at most 5.
  std::vector<std::string> interval_changes() const;
};

// How a CSV-form log is read: session.yaml biotac.columns (native name ->
// the file's column or `*` pattern) and biotac.time_unit; `manifest` is the
// session.yaml that messages about these keys name.
struct BiotacReadOptions {
  std::vector<std::pair<std::string, std::string>> columns;
  std::optional<std::string> time_unit;  // s ms us ns; none: seconds
  std::string manifest = "session.yaml";
};

// Reads biotac.csv in the native (or mapped) or the ROS form. `ros_fingers`
// is the order of tactiles[k] (session.yaml biotac.fingers). `push_finger`
// must be present. A CSV-form log's problems come in one InputError.
BiotacLog read_biotac_log(const std::string& path,
                          const std::vector<std::string>& ros_fingers,
                          const std::string& push_finger,
                          const BiotacReadOptions& options = {});

}  // namespace pushlab
