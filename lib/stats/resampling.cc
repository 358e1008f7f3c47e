#include "pushlab/stats/resampling.h"

#include <algorithm>

namespace pushlab {

double percentile(std::vector<double> values, double q) {
  std::sort(values.begin(), values.end());
  const double pos = q * (values.size() - 1);
  const size_t i = static_cast<size_t>(pos);
  return i + 1 < values.size()
             ? values[i] + (pos - i) * (values[i + 1] - values[i])
             : values[i];
}

}  // namespace pushlab
