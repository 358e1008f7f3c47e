#pragma once

// Test and bench helper: the p-quantile of values, interpolated between the
// two nearest ranks (NaN when there are none).
#include <algorithm>
#include <cmath>
#include <vector>

namespace pushlab::test {

inline double percentile(std::vector<double> values, double p) {
  if (values.empty()) return NAN;
  std::sort(values.begin(), values.end());
  const double pos = p * static_cast<double>(values.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(values.size() - 1, lo + 1);
  return values[lo] +
         (pos - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

}  // namespace pushlab::test
