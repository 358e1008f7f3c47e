#pragma once

// Where the BioTac readers put the rows they accept: every row's time into
// the timeline, the rows to keep into the log (BiotacReadOptions::keep), each
// row to the sinks.

#include <string>
#include <vector>

#include "pushlab/io/biotac_log.h"

namespace pushlab {

class BiotacRows {
 public:
  BiotacRows(BiotacLog& log, const BiotacReadOptions& options);

  // The row's channels, once before the first row: each one's name and its
  // finger when it is a PDC column ("" otherwise).
  void set_channels(const std::vector<std::string>& names,
                    const std::vector<std::string>& pdc_fingers);
  bool has_channels() const { return channels_set_; }
  // One accepted row; `line` is kept beside every row when all are kept.
  void add(double t, const std::vector<double>& values, long line);
  // Tells the sinks the log ended.
  void finish();

  // Every time so far was later than the one before.
  bool times_increase() const { return times_increase_; }
  // For a log read in one pass that has fewer than 2 rows or times that do
  // not increase: an InputError naming the first line whose time does not,
  // as check_times words it (without the why, which needs every earlier
  // time).
  [[noreturn]] void throw_streamed_problem(const std::string& path) const;
  bool keeps_all() const { return !windows_; }
  const std::vector<long>& lines() const { return lines_; }

 private:
  bool inside(double t_session);
  void store(double t, const std::vector<double>& values);

  BiotacLog& log_;
  const BiotacReadOptions& options_;
  const std::vector<std::pair<double, double>>* windows_ = nullptr;
  std::vector<std::pair<double, double>> merged_;
  size_t window_ = 0;
  bool channels_set_ = false;
  std::vector<std::vector<double>*> stored_;  // per channel, or null
  std::vector<size_t> pdc_channels_;          // sinks' order
  std::vector<double> sink_pdc_;
  std::vector<long> lines_;
  bool times_increase_ = true;
  bool have_last_ = false;
  double last_t_ = 0;
  long last_line_ = 0;
  long first_time_problem_line_ = 0;
  std::string first_time_problem_;
  // The last row not kept, kept after all when the next one is.
  bool pending_ = false;
  double pending_t_ = 0;
  std::vector<double> pending_values_;
  bool keep_next_ = false;
  bool last_kept_ = false;
};

// A log already in memory (a bag's) to `sinks`, as a stream would give it.
void replay_rows(const BiotacLog& log, double clock_offset_s,
                 const std::vector<BiotacRowSink*>& sinks);

}  // namespace pushlab
