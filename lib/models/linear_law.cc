#include "pushlab/models/linear_law.h"

#include <cmath>
#include <map>
#include <stdexcept>

#include "pushlab/stats/linear_regression.h"

namespace pushlab {
namespace {

LawFit law_fit_of(const LinearFit& f, const std::vector<std::string>& names) {
  LawFit out;
  for (size_t k = 0; k < names.size(); ++k) {
    out.params.push_back(
        {names[k], f.beta(k), f.se(k), f.ci_low(k), f.ci_high(k)});
  }
  out.covariance = f.covariance;
  out.r2 = f.r2;
  out.resid_sd = f.resid_sd;
  out.t_quantile = f.t_quantile;
  out.n = f.n;
  out.dof = f.dof;
  out.residuals.assign(f.residuals.data(), f.residuals.data() + f.n);
  return out;
}

}  // namespace

LineLaw fit_line_law(const std::vector<double>& x,
                     const std::vector<double>& y) {
  LineLaw law;
  std::vector<double> xs, ys;
  for (size_t i = 0; i < x.size(); ++i) {
    if (std::isnan(x[i]) || std::isnan(y[i])) {
      ++law.left_out;
      continue;
    }
    xs.push_back(x[i]);
    ys.push_back(y[i]);
  }
  const long n = static_cast<long>(xs.size());
  Eigen::MatrixXd design(n, 2);
  Eigen::VectorXd target(n);
  for (long i = 0; i < n; ++i) {
    design(i, 0) = xs[i];
    design(i, 1) = 1;
    target(i) = ys[i];
  }
  // A single x value makes slope and intercept collinear: say so in the
  // law's words rather than the design's.
  bool one_x = n > 0;
  for (long i = 1; i < n; ++i) one_x = one_x && xs[i] == xs[0];
  if (one_x && n >= 3) {
    throw std::invalid_argument("every point has the same x (" +
                                std::to_string(xs[0]) +
                                "): the slope is not identifiable");
  }
  DesignProblem problem;
  const auto f = fit_linear(design, target, {"slope", "intercept"}, &problem);
  if (!f) throw std::invalid_argument(problem.what);
  law.fit = law_fit_of(*f, {"slope", "intercept"});
  law.fit.x = xs;
  law.fit.y = ys;
  return law;
}

GroupMeans means_by_x(const std::vector<double>& x,
                      const std::vector<double>& y) {
  std::map<double, std::pair<double, long>> sums;
  for (size_t i = 0; i < x.size(); ++i) {
    if (std::isnan(x[i]) || std::isnan(y[i])) continue;
    auto& s = sums[x[i]];
    s.first += y[i];
    ++s.second;
  }
  GroupMeans g;
  for (const auto& [value, s] : sums) {
    g.x.push_back(value);
    g.mean.push_back(s.first / s.second);
    g.n.push_back(s.second);
  }
  return g;
}

BandPoint line_band(const LawFit& fit, double x0) {
  Eigen::Vector2d v(x0, 1);
  const double mean = fit.params[0].value * x0 + fit.params[1].value;
  return {mean,
          fit.t_quantile * std::sqrt(std::max(0.0, v.dot(fit.covariance * v)))};
}

LinearMap fit_linear_map(const std::vector<std::vector<double>>& columns,
                         const std::vector<std::string>& names,
                         const std::vector<double>& y) {
  LinearMap m;
  std::vector<size_t> rows;
  for (size_t i = 0; i < y.size(); ++i) {
    bool ok = !std::isnan(y[i]);
    for (const auto& c : columns) ok = ok && !std::isnan(c[i]);
    if (ok)
      rows.push_back(i);
    else
      ++m.left_out;
  }
  const long n = static_cast<long>(rows.size()),
             p = static_cast<long>(columns.size()) + 1;
  Eigen::MatrixXd design(n, p);
  Eigen::VectorXd target(n);
  for (long r = 0; r < n; ++r) {
    for (long k = 0; k + 1 < p; ++k) design(r, k) = columns[k][rows[r]];
    design(r, p - 1) = 1;
    target(r) = y[rows[r]];
  }
  std::vector<std::string> all = names;
  all.push_back("intercept");
  DesignProblem problem;
  const auto f = fit_linear(design, target, all, &problem);
  if (!f) throw std::invalid_argument(problem.what);
  m.fit = law_fit_of(*f, all);
  m.fit.y.assign(target.data(), target.data() + n);
  const Eigen::VectorXd fitted = design * f->beta;
  m.fitted.assign(fitted.data(), fitted.data() + n);
  return m;
}

}  // namespace pushlab
