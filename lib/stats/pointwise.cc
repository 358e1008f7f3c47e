#include "pushlab/stats/pointwise.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "pushlab/stats/robust.h"
#include "pushlab/stats/summary.h"

namespace pushlab {

PointwiseSummary summarize_pointwise(const std::vector<GridCurve>& curves) {
  PointwiseSummary out;
  if (curves.empty()) return out;
  const size_t length = curves.front().size();
  for (const GridCurve& c : curves) {
    if (c.size() != length)
      throw std::invalid_argument(
          "summarize_pointwise: curves differ in length");
  }
  out.n.assign(length, 0);
  out.mean.assign(length, std::nullopt);
  out.sd.assign(length, std::nullopt);
  out.median.assign(length, std::nullopt);
  std::vector<double> values;
  for (size_t k = 0; k < length; ++k) {
    values.clear();
    for (const GridCurve& c : curves) {
      if (c[k]) values.push_back(*c[k]);
    }
    const Summary s = summarize(values);
    out.n[k] = s.n;
    out.mean[k] = s.mean;
    out.sd[k] = s.sd;
    out.median[k] = median(values);
  }
  return out;
}

GridCurve running_median(const GridCurve& curve, int half_width) {
  const long length = static_cast<long>(curve.size());
  GridCurve out(curve.size());
  std::vector<double> window;
  for (long k = 0; k < length; ++k) {
    if (!curve[k]) continue;
    window.clear();
    const long from = std::max(0L, k - half_width);
    const long to = std::min(length - 1, k + half_width);
    for (long j = from; j <= to; ++j) {
      if (curve[j]) window.push_back(*curve[j]);
    }
    out[k] = median(window);
  }
  return out;
}

namespace {

// The weighted least-squares quadratic through (j - k, y_j) around k, its
// value at k; the weighted mean where the quadratic is not determined.
std::optional<double> local_quadratic(const GridCurve& y,
                                      const std::vector<double>& robustness,
                                      long k, int half_width) {
  double s[5] = {0, 0, 0, 0, 0}, t[3] = {0, 0, 0};
  const long n = static_cast<long>(y.size());
  for (long j = std::max(0L, k - half_width);
       j <= std::min(n - 1, k + half_width); ++j) {
    if (!y[j] || robustness[j] <= 0) continue;
    const double u = std::fabs(static_cast<double>(j - k)) / (half_width + 1);
    const double tricube = std::pow(1 - u * u * u, 3);
    const double w = tricube * robustness[j];
    const double x = static_cast<double>(j - k);
    double power = w;
    for (int p = 0; p < 5; ++p, power *= x) s[p] += power;
    t[0] += w * *y[j];
    t[1] += w * x * *y[j];
    t[2] += w * x * x * *y[j];
  }
  if (!(s[0] > 0)) return std::nullopt;
  // Normal equations [s0 s1 s2; s1 s2 s3; s2 s3 s4] c = t, c[0] by Cramer.
  const double det = s[0] * (s[2] * s[4] - s[3] * s[3]) -
                     s[1] * (s[1] * s[4] - s[3] * s[2]) +
                     s[2] * (s[1] * s[3] - s[2] * s[2]);
  if (std::fabs(det) <= 1e-12 * s[0] * s[2] * s[4]) return t[0] / s[0];
  const double num = t[0] * (s[2] * s[4] - s[3] * s[3]) -
                     s[1] * (t[1] * s[4] - s[3] * t[2]) +
                     s[2] * (t[1] * s[3] - s[2] * t[2]);
  return num / det;
}

}  // namespace

GridCurve robust_local_fit(const GridCurve& curve, int half_width,
                           int iterations) {
  const size_t n = curve.size();
  std::vector<double> robustness(n, 1.0);
  GridCurve fit(n);
  for (int it = 0; it <= iterations; ++it) {
    for (size_t k = 0; k < n; ++k) {
      if (curve[k])
        fit[k] = local_quadratic(curve, robustness, static_cast<long>(k),
                                 half_width);
    }
    if (it == iterations) break;
    std::vector<double> residuals;
    for (size_t k = 0; k < n; ++k) {
      if (curve[k] && fit[k])
        residuals.push_back(std::fabs(*curve[k] - *fit[k]));
    }
    const std::optional<double> scale = median(residuals);
    if (!scale || !(*scale > 0)) break;
    for (size_t k = 0; k < n; ++k) {
      if (!curve[k] || !fit[k]) continue;
      const double u = (*curve[k] - *fit[k]) / (6 * *scale);
      robustness[k] = std::fabs(u) < 1 ? (1 - u * u) * (1 - u * u) : 0.0;
    }
  }
  return fit;
}

}  // namespace pushlab
