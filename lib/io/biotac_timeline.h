#pragma once

#include <map>
#include <string>
#include <vector>

namespace pushlab {

// What a BioTac log's times say, gathered one row at a time while the log
// streams: the row count, the first and last time, an exact median interval
// (from how often each interval occurs), the gaps and the changes of rate.
// Its memory grows with the distinct intervals and the gaps, not the rows.
class BiotacTimeline {
 public:
  // Intervals longer than this may be gaps (gaps() takes the larger of it
  // and twice the median).
  static constexpr double kMinGapS = 0.1;

  // Times in file order (strictly increasing in a valid log).
  void add(double t);
  static BiotacTimeline of(const std::vector<double>& t);

  long long rows() const { return rows_; }
  double first() const { return first_; }
  double last() const { return last_; }
  double median_interval() const;

  struct Gap {
    double t_from;
    double t_to;
  };
  // Intervals longer than kMinGapS and than twice the median interval, so
  // that a slow but regular log does not count every interval.
  std::vector<Gap> gaps() const;
  // Warnings where the sampling rate changes (a block of 50 intervals whose
  // median is 1.5x or more that of the block before), at most 5; `file`
  // names the log.
  std::vector<std::string> interval_changes(const std::string& file) const;

 private:
  static constexpr size_t kBlock = 50;
  static constexpr size_t kListed = 5;
  struct RateChange {
    double from_s;
    double to_s;
    double near_t;
  };
  void close_block();

  long long rows_ = 0;
  double first_ = 0;
  double last_ = 0;
  std::map<double, long long> interval_counts_;
  std::vector<Gap> long_intervals_;
  std::vector<double> block_;  // the current block's intervals
  double block_start_ = 0;     // the time before its first interval
  double previous_median_ = 0;
  std::vector<RateChange> changes_;
};

}  // namespace pushlab
