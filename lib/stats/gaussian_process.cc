#include "pushlab/stats/gaussian_process.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "pushlab/stats/nelder_mead.h"

namespace pushlab {
namespace {

constexpr double kSqrt5 = 2.23606797749978969641;
constexpr double kTwoPi = 6.28318530717958647693;
// Added to the correlation matrix's diagonal only when it does not factorise
// as it is (nearly noise-free data, rounding).
constexpr double kJitter = 1e-10;

bool row_less(const Eigen::MatrixXd& x, Eigen::Index a, Eigen::Index b) {
  for (Eigen::Index c = 0; c < x.cols(); ++c) {
    if (x(a, c) != x(b, c)) return x(a, c) < x(b, c);
  }
  return false;
}

double weighted_mean(const GpData& data) {
  if (data.n == 0) return 0;
  return data.means.dot(data.counts) / static_cast<double>(data.n);
}

// A = C + lambda diag(1 / n_i).
Eigen::MatrixXd noisy_correlation(const GpData& data,
                                  const Eigen::VectorXd& length_scales,
                                  double noise_ratio) {
  const Eigen::Index m = data.inputs.rows();
  Eigen::MatrixXd a(m, m);
  for (Eigen::Index i = 0; i < m; ++i) {
    const Eigen::VectorXd xi = data.inputs.row(i).transpose();
    a(i, i) = 1 + noise_ratio / data.counts[i];
    for (Eigen::Index j = 0; j < i; ++j) {
      a(i, j) = a(j, i) = matern52_correlation(
          xi, data.inputs.row(j).transpose(), length_scales);
    }
  }
  return a;
}

// The smallest signal variance allowed: data that show no variation (one
// push) still get a posterior sd, so that the acquisition prefers the
// directions far from the pushes.
double signal_variance_floor(double prior_mean) {
  const double scale = 1e-6 * std::max(1.0, std::fabs(prior_mean));
  return scale * scale;
}

// The log marginal likelihood of all n observations (docs/methods.md 10)
// given the factorised A, Q = y' A^-1 y, sigma_f^2 and lambda.
double log_likelihood(const GpData& data, const Eigen::LLT<Eigen::MatrixXd>& a,
                      double q, double signal_variance, double noise_ratio) {
  const double n = static_cast<double>(data.n);
  const double m = static_cast<double>(data.inputs.rows());
  const double ss = data.within_ss.sum();
  const double log_det = 2 * a.matrixLLT().diagonal().array().log().sum();
  const double log_counts = data.counts.array().log().sum();
  return -0.5 * (q / signal_variance + ss / (noise_ratio * signal_variance) +
                 n * std::log(kTwoPi * signal_variance) + log_det +
                 (n - m) * std::log(noise_ratio) + log_counts);
}

Eigen::LLT<Eigen::MatrixXd> factorise(Eigen::MatrixXd a) {
  Eigen::LLT<Eigen::MatrixXd> llt(a);
  if (llt.info() == Eigen::Success) return llt;
  a.diagonal().array() += kJitter * a.diagonal().maxCoeff();
  return Eigen::LLT<Eigen::MatrixXd>(a);
}

struct ProfiledFit {
  double log_likelihood = -INFINITY;
  double signal_variance = 0;
};

// The likelihood at (length scales, lambda) with sigma_f^2 at its maximum
// (Q + SS / lambda) / n.
ProfiledFit profiled(const GpData& data, double prior_mean,
                     const Eigen::VectorXd& length_scales, double noise_ratio) {
  const Eigen::LLT<Eigen::MatrixXd> a =
      factorise(noisy_correlation(data, length_scales, noise_ratio));
  if (a.info() != Eigen::Success) return {};
  const Eigen::VectorXd centred = data.means.array() - prior_mean;
  const double q = centred.dot(a.solve(centred));
  const double variance = std::max(
      (q + data.within_ss.sum() / noise_ratio) / static_cast<double>(data.n),
      signal_variance_floor(prior_mean));
  return {log_likelihood(data, a, q, variance, noise_ratio), variance};
}

GpData subset(const GpData& data, int max_inputs) {
  const Eigen::Index m = data.inputs.rows();
  if (m <= max_inputs) return data;
  GpData s;
  s.inputs.resize(max_inputs, data.inputs.cols());
  s.means.resize(max_inputs);
  s.counts.resize(max_inputs);
  s.within_ss.resize(max_inputs);
  for (int i = 0; i < max_inputs; ++i) {
    const Eigen::Index r = static_cast<Eigen::Index>(i) * m / max_inputs;
    s.inputs.row(i) = data.inputs.row(r);
    s.means[i] = data.means[r];
    s.counts[i] = data.counts[r];
    s.within_ss[i] = data.within_ss[r];
  }
  s.n = static_cast<long>(s.counts.sum());
  return s;
}

}  // namespace

double matern52_correlation(const GpPoint& a, const GpPoint& b,
                            const Eigen::VectorXd& length_scales) {
  const double r = (a - b).cwiseQuotient(length_scales).norm();
  return (1 + kSqrt5 * r + 5 * r * r / 3) * std::exp(-kSqrt5 * r);
}

GpData aggregate_observations(const Eigen::MatrixXd& inputs,
                              const Eigen::VectorXd& values) {
  std::vector<Eigen::Index> order(static_cast<size_t>(inputs.rows()));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](auto a, auto b) { return row_less(inputs, a, b); });
  std::vector<std::vector<Eigen::Index>> groups;
  for (size_t k = 0; k < order.size(); ++k) {
    if (k == 0 || row_less(inputs, order[k - 1], order[k]))
      groups.emplace_back();
    groups.back().push_back(order[k]);
  }
  GpData data;
  const auto m = static_cast<Eigen::Index>(groups.size());
  data.inputs.resize(m, inputs.cols());
  data.means.resize(m);
  data.counts.resize(m);
  data.within_ss.resize(m);
  for (Eigen::Index g = 0; g < m; ++g) {
    const auto& rows = groups[static_cast<size_t>(g)];
    double sum = 0;
    for (Eigen::Index r : rows) sum += values[r];
    const double mean = sum / static_cast<double>(rows.size());
    double ss = 0;
    for (Eigen::Index r : rows) ss += (values[r] - mean) * (values[r] - mean);
    data.inputs.row(g) = inputs.row(rows.front());
    data.means[g] = mean;
    data.counts[g] = static_cast<double>(rows.size());
    data.within_ss[g] = ss;
  }
  data.n = static_cast<long>(inputs.rows());
  return data;
}

GaussianProcess::GaussianProcess(GpData data, GpHyperparameters hyper,
                                 double prior_mean)
    : data_(std::move(data)),
      hyper_(std::move(hyper)),
      prior_mean_(prior_mean) {
  const double signal_variance = hyper_.signal_sd * hyper_.signal_sd;
  const double noise_ratio =
      hyper_.noise_sd * hyper_.noise_sd / signal_variance;
  const Eigen::MatrixXd a =
      noisy_correlation(data_, hyper_.length_scales, noise_ratio);
  const Eigen::LLT<Eigen::MatrixXd> a_chol = factorise(a);
  const Eigen::VectorXd centred = data_.means.array() - prior_mean_;
  const double q = centred.dot(a_chol.solve(centred));
  log_likelihood_ =
      log_likelihood(data_, a_chol, q, signal_variance, noise_ratio);
  chol_ = factorise(signal_variance * a);
  weights_ = chol_.solve(centred);
}

Eigen::VectorXd GaussianProcess::correlations(
    const Eigen::VectorXd& input) const {
  Eigen::VectorXd c(data_.inputs.rows());
  for (Eigen::Index i = 0; i < c.size(); ++i) {
    c[i] = matern52_correlation(input, data_.inputs.row(i).transpose(),
                                hyper_.length_scales);
  }
  return c;
}

GpPrediction GaussianProcess::predict(const Eigen::VectorXd& input) const {
  const double signal_variance = hyper_.signal_sd * hyper_.signal_sd;
  const Eigen::VectorXd k = signal_variance * correlations(input);
  const Eigen::VectorXd v = chol_.matrixL().solve(k);
  return {prior_mean_ + k.dot(weights_),
          std::max(0.0, signal_variance - v.squaredNorm())};
}

Eigen::MatrixXd GaussianProcess::cross_covariance(
    const Eigen::MatrixXd& inputs) const {
  const double signal_variance = hyper_.signal_sd * hyper_.signal_sd;
  Eigen::MatrixXd k(data_.inputs.rows(), inputs.rows());
  for (Eigen::Index j = 0; j < inputs.rows(); ++j)
    k.col(j) = signal_variance * correlations(inputs.row(j).transpose());
  return k;
}

GaussianProcess::Predictions GaussianProcess::predict_all(
    const Eigen::MatrixXd& inputs) const {
  Posterior p = posterior_at(inputs);
  return {std::move(p.mean), std::move(p.variance)};
}

GaussianProcess::Posterior GaussianProcess::posterior_at(
    const Eigen::MatrixXd& inputs) const {
  const double signal_variance = hyper_.signal_sd * hyper_.signal_sd;
  const Eigen::MatrixXd k = cross_covariance(inputs);
  Posterior p;
  p.whitened = chol_.matrixL().solve(k);
  p.mean = (k.transpose() * weights_).array() + prior_mean_;
  p.variance =
      (signal_variance - p.whitened.colwise().squaredNorm().transpose().array())
          .cwiseMax(0.0);
  return p;
}

double GaussianProcess::prior_covariance(const GpPoint& a,
                                         const GpPoint& b) const {
  return hyper_.signal_sd * hyper_.signal_sd *
         matern52_correlation(a, b, hyper_.length_scales);
}

Eigen::MatrixXd GaussianProcess::posterior_covariance(
    const Eigen::MatrixXd& inputs) const {
  const double signal_variance = hyper_.signal_sd * hyper_.signal_sd;
  const Eigen::Index t = inputs.rows();
  Eigen::MatrixXd prior(t, t);
  for (Eigen::Index j = 0; j < t; ++j) {
    const Eigen::VectorXd xj = inputs.row(j).transpose();
    for (Eigen::Index i = 0; i <= j; ++i) {
      prior(i, j) = prior(j, i) =
          signal_variance * matern52_correlation(inputs.row(i).transpose(), xj,
                                                 hyper_.length_scales);
    }
  }
  const Eigen::MatrixXd v = chol_.matrixL().solve(cross_covariance(inputs));
  return prior - v.transpose() * v;
}

GaussianProcess GaussianProcess::with_observation(const Eigen::VectorXd& input,
                                                  double value) const {
  GpData d = data_;
  for (Eigen::Index i = 0; i < d.inputs.rows(); ++i) {
    if (d.inputs.row(i).transpose() != input) continue;
    const double n = d.counts[i];
    // Welford's update of the mean and the sum of squares.
    d.within_ss[i] += n / (n + 1) * (value - d.means[i]) * (value - d.means[i]);
    d.means[i] += (value - d.means[i]) / (n + 1);
    d.counts[i] = n + 1;
    d.n += 1;
    return GaussianProcess(std::move(d), hyper_, prior_mean_);
  }
  // A new input: appended (the rows stay distinct; their order only matters
  // for the bits of the result, and it is the same on every run).
  Eigen::MatrixXd inputs(d.inputs.rows() + 1, input.size());
  inputs << d.inputs, input.transpose();
  d.inputs = inputs;
  d.means.conservativeResize(d.means.size() + 1);
  d.means[d.means.size() - 1] = value;
  d.counts.conservativeResize(d.counts.size() + 1);
  d.counts[d.counts.size() - 1] = 1;
  d.within_ss.conservativeResize(d.within_ss.size() + 1);
  d.within_ss[d.within_ss.size() - 1] = 0;
  d.n += 1;
  return GaussianProcess(std::move(d), hyper_, prior_mean_);
}

GaussianProcess fit_gaussian_process(const GpData& data,
                                     const GpFitOptions& options) {
  const double prior_mean = weighted_mean(data);
  const Eigen::Index d = data.inputs.cols();
  const Eigen::VectorXd log_lower = options.length_lower.array().log();
  const Eigen::VectorXd log_upper = options.length_upper.array().log();
  Eigen::VectorXd lower(d + 1), upper(d + 1);
  lower << log_lower, std::log(options.noise_ratio_lower);
  upper << log_upper, std::log(options.noise_ratio_upper);
  auto hyper_at = [&](const Eigen::VectorXd& p, double signal_variance) {
    GpHyperparameters h;
    h.length_scales = p.head(d).array().exp();
    h.signal_sd = std::sqrt(signal_variance);
    h.noise_sd = std::sqrt(std::exp(p[d]) * signal_variance);
    return h;
  };
  auto start_at = [&](double fraction) {
    Eigen::VectorXd p(d + 1);
    p << log_lower + fraction * (log_upper - log_lower), std::log(0.1);
    return Eigen::VectorXd(p.cwiseMax(lower).cwiseMin(upper));
  };
  if (data.inputs.rows() < 3) {
    const Eigen::VectorXd p = start_at(0.5);
    const ProfiledFit fit =
        profiled(data, prior_mean, p.head(d).array().exp(), std::exp(p[d]));
    return GaussianProcess(data, hyper_at(p, fit.signal_variance), prior_mean);
  }
  const GpData fit_data = subset(data, options.max_fit_inputs);
  auto objective = [&](const Eigen::VectorXd& p) {
    const ProfiledFit fit =
        profiled(fit_data, prior_mean, p.head(d).array().exp(), std::exp(p[d]));
    return std::isfinite(fit.log_likelihood) ? -fit.log_likelihood : 1e300;
  };
  std::vector<Eigen::VectorXd> starts{start_at(0.3), start_at(0.5),
                                      start_at(0.7)};
  for (const GpHyperparameters& h : options.warm_starts) {
    Eigen::VectorXd p(d + 1);
    p << h.length_scales.array().log(),
        std::log(h.noise_sd * h.noise_sd / (h.signal_sd * h.signal_sd));
    starts.push_back(p.cwiseMax(lower).cwiseMin(upper));
  }
  NelderMeadResult best;
  best.value = INFINITY;
  for (const Eigen::VectorXd& start : starts) {
    const NelderMeadResult r = nelder_mead(objective, start, lower, upper, 0.7,
                                           options.evaluations_per_start);
    if (r.value < best.value) best = r;
  }
  const ProfiledFit fit = profiled(
      data, prior_mean, best.x.head(d).array().exp(), std::exp(best.x[d]));
  return GaussianProcess(data, hyper_at(best.x, fit.signal_variance),
                         prior_mean);
}

}  // namespace pushlab
