#include "pushlab/io/biotac_timeline.h"

#include <fmt/format.h>

#include <algorithm>

namespace pushlab {

void BiotacTimeline::add(double t) {
  if (rows_ == 0) {
    first_ = t;
  } else {
    const double dt = t - last_;
    ++interval_counts_[dt];
    if (dt > kMinGapS) long_intervals_.push_back({last_, t});
    if (block_.empty()) block_start_ = last_;
    block_.push_back(dt);
    if (block_.size() == kBlock) close_block();
  }
  last_ = t;
  ++rows_;
}

BiotacTimeline BiotacTimeline::of(const std::vector<double>& t) {
  BiotacTimeline timeline;
  for (double v : t) timeline.add(v);
  return timeline;
}

// The median over the count map: the value of rank (n - 1) / 2, and for an
// even n the mean with the one below it, as a sort of every interval gives.
double BiotacTimeline::median_interval() const {
  if (rows_ < 2) return 0;
  const long long n = rows_ - 1;
  const long long mid = n / 2;
  double lower = 0, upper = 0;
  long long seen = 0;
  for (const auto& [dt, count] : interval_counts_) {
    if (seen <= mid - 1 && mid - 1 < seen + count) lower = dt;
    if (seen <= mid && mid < seen + count) {
      upper = dt;
      break;
    }
    seen += count;
  }
  return n % 2 == 1 ? upper : 0.5 * (lower + upper);
}

std::vector<BiotacTimeline::Gap> BiotacTimeline::gaps() const {
  std::vector<Gap> out;
  const double threshold = std::max(kMinGapS, 2.0 * median_interval());
  for (const Gap& g : long_intervals_) {
    if (g.t_to - g.t_from > threshold) out.push_back(g);
  }
  return out;
}

// A block's median against the one before: 1.5x either way is a change.
void BiotacTimeline::close_block() {
  std::nth_element(block_.begin(), block_.begin() + kBlock / 2, block_.end());
  const double median = block_[kBlock / 2];
  const double previous = previous_median_;
  if (previous > 0 && (median > 1.5 * previous || previous > 1.5 * median) &&
      changes_.size() < kListed) {
    changes_.push_back({previous, median, block_start_});
  }
  previous_median_ = median;
  block_.clear();
}

std::vector<std::string> BiotacTimeline::interval_changes(
    const std::string& file) const {
  std::vector<std::string> out;
  for (const RateChange& c : changes_) {
    out.push_back(fmt::format(
        "{}: the sample interval changes from {:.4f} s to {:.4f} s near t "
        "= {:.3f} s (BioTac clock): instants are interpolated at either rate",
        file, c.from_s, c.to_s, c.near_t));
  }
  return out;
}

}  // namespace pushlab
