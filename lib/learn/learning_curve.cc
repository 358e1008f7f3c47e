#include "pushlab/learn/learning_curve.h"

#include <algorithm>
#include <cmath>

namespace pushlab {

std::vector<double> centred_moving_average(const std::vector<double>& v,
                                           int window) {
  const long n = static_cast<long>(v.size());
  std::vector<double> prefix(v.size() + 1, 0.0);
  for (long i = 0; i < n; ++i) prefix[i + 1] = prefix[i] + v[i];
  const long before = (window - 1) / 2, after = window - 1 - before;
  std::vector<double> out(v.size());
  for (long i = 0; i < n; ++i) {
    const long lo = std::max(0L, i - before), hi = std::min(n - 1, i + after);
    out[i] = (prefix[hi + 1] - prefix[lo]) / static_cast<double>(hi - lo + 1);
  }
  return out;
}

int smoothing_window(size_t episodes, const PlateauSettings& s) {
  return std::max(1, static_cast<int>(std::lround(
                         s.smooth_fraction * static_cast<double>(episodes))));
}

PlateauResult episodes_to_plateau(const std::vector<double>& curve,
                                  const PlateauSettings& s) {
  PlateauResult r;
  if (curve.empty()) return r;
  const size_t n = curve.size();
  const int w = smoothing_window(n, s);
  const size_t tail = std::max<size_t>(
      1, static_cast<size_t>(
             std::lround(s.tail_fraction * static_cast<double>(n))));
  double sum = 0;
  for (size_t i = n - tail; i < n; ++i) sum += curve[i];
  r.plateau = sum / static_cast<double>(tail);
  sum = 0;
  const size_t head = std::min<size_t>(n, static_cast<size_t>(w));
  for (size_t i = 0; i < head; ++i) sum += curve[i];
  r.initial = sum / static_cast<double>(head);
  r.threshold = r.initial + s.level * (r.plateau - r.initial);
  if (!(r.plateau > r.initial)) return r;
  const std::vector<double> smooth = centred_moving_average(curve, w);
  for (size_t i = 0; i < n; ++i) {
    if (smooth[i] >= r.threshold) {
      r.episodes = static_cast<long>(i + 1);
      break;
    }
  }
  return r;
}

}  // namespace pushlab
