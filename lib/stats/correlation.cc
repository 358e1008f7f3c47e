#include "pushlab/stats/correlation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace pushlab {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

// Centred second moments of the rows where both x and y are present.
struct Moments {
  long n = 0;
  double mean_x = 0, mean_y = 0;
  double sxx = 0, syy = 0, sxy = 0;
};

Moments moments(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size()) {
    throw std::invalid_argument("correlation: columns of different length");
  }
  Moments m;
  double sum_x = 0, sum_y = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    if (std::isnan(x[i]) || std::isnan(y[i])) continue;
    ++m.n;
    sum_x += x[i];
    sum_y += y[i];
  }
  if (m.n == 0) return m;
  m.mean_x = sum_x / static_cast<double>(m.n);
  m.mean_y = sum_y / static_cast<double>(m.n);
  // Second pass about the means: no cancellation for large offsets.
  for (size_t i = 0; i < x.size(); ++i) {
    if (std::isnan(x[i]) || std::isnan(y[i])) continue;
    const double dx = x[i] - m.mean_x, dy = y[i] - m.mean_y;
    m.sxx += dx * dx;
    m.syy += dy * dy;
    m.sxy += dx * dy;
  }
  return m;
}

std::optional<double> pearson_of(const Moments& m) {
  if (m.n < 2 || !(m.sxx > 0) || !(m.syy > 0)) return std::nullopt;
  // Clamped: rounding can push |r| of an exact line a hair past 1.
  return std::clamp(m.sxy / std::sqrt(m.sxx * m.syy), -1.0, 1.0);
}

}  // namespace

CorrelationMatrix correlation_matrix(
    const std::vector<std::vector<double>>& columns) {
  const Eigen::Index k = static_cast<Eigen::Index>(columns.size());
  CorrelationMatrix c;
  c.covariance = Eigen::MatrixXd::Constant(k, k, kNan);
  c.correlation = Eigen::MatrixXd::Constant(k, k, kNan);
  c.pairs = Eigen::MatrixXi::Zero(k, k);
  for (Eigen::Index i = 0; i < k; ++i) {
    for (Eigen::Index j = i; j < k; ++j) {
      const Moments m = moments(columns[i], columns[j]);
      c.pairs(i, j) = c.pairs(j, i) = static_cast<int>(m.n);
      if (m.n >= 2) {
        c.covariance(i, j) = c.covariance(j, i) =
            m.sxy / static_cast<double>(m.n - 1);
      }
      if (const auto r = pearson_of(m)) {
        c.correlation(i, j) = c.correlation(j, i) = i == j ? 1.0 : *r;
      }
    }
  }
  return c;
}

std::optional<Line> least_squares_line(const std::vector<double>& x,
                                       const std::vector<double>& y) {
  const Moments m = moments(x, y);
  if (m.n < 2 || !(m.sxx > 0)) return std::nullopt;
  Line line;
  line.slope = m.sxy / m.sxx;
  line.intercept = m.mean_y - line.slope * m.mean_x;
  return line;
}

}  // namespace pushlab
