#include "pushlab/stats/local_polynomial.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <map>

namespace pushlab {

double tricube(double u) {
  const double a = 1 - std::abs(u) * std::abs(u) * std::abs(u);
  return a > 0 ? a * a * a : 0;
}

std::vector<double> local_fit_row(const std::vector<double>& dt,
                                  const std::vector<double>& w, int degree) {
  const int m = static_cast<int>(dt.size());
  int p = std::min(degree, m - 1) + 1;
  if (p < 1) return {};
  Eigen::MatrixXd x(m, p);
  for (int j = 0; j < m; ++j) {
    double power = 1;
    for (int k = 0; k < p; ++k, power *= dt[j]) x(j, k) = power;
  }
  const Eigen::VectorXd wv = Eigen::Map<const Eigen::VectorXd>(w.data(), m);
  const Eigen::MatrixXd xtw = x.transpose() * wv.asDiagonal();
  const Eigen::MatrixXd normal = xtw * x;
  Eigen::LDLT<Eigen::MatrixXd> ldlt(normal);
  if (ldlt.info() != Eigen::Success || ldlt.rcond() < 1e-12) return {};
  // Row 0 of (X^T W X)^-1 X^T W: the value at dt = 0.
  const Eigen::VectorXd e0 = Eigen::VectorXd::Unit(p, 0);
  const Eigen::VectorXd a = ldlt.solve(e0);
  const Eigen::VectorXd row = xtw.transpose() * a;
  return std::vector<double>(row.data(), row.data() + m);
}

std::vector<double> local_fit_autocovariance(double half_window_frames,
                                             int degree, int max_lag) {
  // The interior row on the grid j = -n..n; the row of an estimate k frames
  // later is the same row shifted by k.
  const int n = static_cast<int>(std::ceil(half_window_frames));
  std::vector<double> dt, w;
  for (int j = -n; j <= n; ++j) {
    const double k = tricube(j / half_window_frames);
    if (k <= 0) continue;
    dt.push_back(j);
    w.push_back(k);
  }
  std::vector<double> out(std::max(0, max_lag) + 1, 0.0);
  const std::vector<double> row = local_fit_row(dt, w, degree);
  if (row.empty()) {
    out[0] = 1;
    return out;
  }
  std::map<int, double> by_offset;
  for (size_t j = 0; j < row.size(); ++j) {
    by_offset[static_cast<int>(dt[j])] = row[j];
  }
  for (size_t lag = 0; lag < out.size(); ++lag) {
    double sum = 0;
    for (const auto& [j, l] : by_offset) {
      const auto other = by_offset.find(j - static_cast<int>(lag));
      if (other != by_offset.end()) sum += l * other->second;
    }
    out[lag] = sum;
  }
  return out;
}

}  // namespace pushlab
