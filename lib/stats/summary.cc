#include "pushlab/stats/summary.h"

#include <cmath>

namespace pushlab {

Summary summarize(const std::vector<double>& values) {
  Summary s;
  s.n = static_cast<long>(values.size());
  if (values.empty()) return s;
  double sum = 0;
  for (double v : values) sum += v;
  const double mean = sum / static_cast<double>(values.size());
  s.mean = mean;
  if (values.size() < 2) return s;
  double squares = 0;
  for (double v : values) squares += (v - mean) * (v - mean);
  s.sd = std::sqrt(squares / static_cast<double>(values.size() - 1));
  return s;
}

}  // namespace pushlab
