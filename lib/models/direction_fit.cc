#include "pushlab/models/direction_fit.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <string>

#include "pushlab/stats/linear_regression.h"
#include "pushlab/stats/student_t.h"

namespace pushlab {
namespace {

constexpr double kDeg = M_PI / 180.0;

// One push's residual sqrt(w) (A cos(alpha - phi) + c - delta); phi in rad.
struct DirectionResidual {
  double alpha, delta, sqrt_weight;
  bool offset;
  template <typename T>
  bool operator()(const T* amplitude, const T* phase, const T* constant,
                  T* residual) const {
    T model = amplitude[0] * cos(T(alpha) - phase[0]);
    if (offset) model += constant[0];
    residual[0] = T(sqrt_weight) * (model - T(delta));
    return true;
  }
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Ceres's rho'(r^2) for its Huber and Cauchy losses: the IRLS weight of a
// residual at the robust solution.
double robust_weight(FitLoss loss, double r, double a) {
  switch (loss) {
    case FitLoss::kHuber:
      return std::fabs(r) <= a ? 1.0 : a / std::fabs(r);
    case FitLoss::kCauchy:
      return 1.0 / (1.0 + (r / a) * (r / a));
    default:
      return 1.0;
  }
}

struct Params {
  double amplitude = 0, phase = 0, constant = 0;
};

void add_residuals(ceres::Problem& problem, Params& p,
                   const std::vector<double>& alpha,
                   const std::vector<double>& delta,
                   const std::vector<double>& weights, bool offset,
                   ceres::LossFunction* loss_for_each) {
  for (size_t i = 0; i < alpha.size(); ++i) {
    auto* cost = new ceres::AutoDiffCostFunction<DirectionResidual, 1, 1, 1, 1>(
        new DirectionResidual{alpha[i], delta[i], std::sqrt(weights[i]),
                              offset});
    problem.AddResidualBlock(cost, loss_for_each, &p.amplitude, &p.phase,
                             &p.constant);
  }
  if (!offset) problem.SetParameterBlockConstant(&p.constant);
}

}  // namespace

const char* loss_name(FitLoss loss) {
  switch (loss) {
    case FitLoss::kHuber:
      return "huber";
    case FitLoss::kCauchy:
      return "cauchy";
    default:
      return "l2";
  }
}

DirectionFit fit_direction(const std::vector<double>& alpha_deg,
                           const std::vector<double>& delta_deg,
                           const DirectionOptions& options) {
  DirectionFit out;
  std::vector<double> alpha, delta, alpha_d;
  std::set<double> distinct;
  for (size_t i = 0; i < alpha_deg.size(); ++i) {
    if (std::isnan(alpha_deg[i]) || std::isnan(delta_deg[i])) {
      ++out.left_out;
      continue;
    }
    alpha_d.push_back(alpha_deg[i]);
    alpha.push_back(alpha_deg[i] * kDeg);
    delta.push_back(delta_deg[i]);
    distinct.insert(std::remainder(alpha_deg[i], 360.0));
  }
  const long n = static_cast<long>(alpha.size());
  const long p = options.offset ? 3 : 2;
  if (static_cast<long>(distinct.size()) < p) {
    throw std::invalid_argument(
        distinct.size() == 1
            ? "every push has the same alpha_deg (" +
                  std::to_string(*distinct.begin()) +
                  "): amplitude and phase are not identifiable"
            : "only " + std::to_string(distinct.size()) +
                  " distinct alpha_deg values for " + std::to_string(p) +
                  " parameters: not identifiable");
  }
  // The closed-form start: delta = c cos(alpha) + s sin(alpha) [+ k] is
  // linear, with A = |(c, s)| and phi = atan2(s, c). It also reports
  // too few points for an uncertainty.
  Eigen::MatrixXd design(n, p);
  Eigen::VectorXd target(n);
  for (long i = 0; i < n; ++i) {
    design(i, 0) = std::cos(alpha[i]);
    design(i, 1) = std::sin(alpha[i]);
    if (options.offset) design(i, 2) = 1;
    target(i) = delta[i];
  }
  DesignProblem problem_text;
  const auto linear = fit_linear(
      design, target, {"cos alpha", "sin alpha", "offset"}, &problem_text);
  if (!linear) throw std::invalid_argument(problem_text.what);
  Params params;
  params.amplitude = std::hypot(linear->beta(0), linear->beta(1));
  params.phase = std::atan2(linear->beta(1), linear->beta(0));
  params.constant = options.offset ? linear->beta(2) : 0;

  // Robust scale from the linear fit's residuals (1.4826 MAD), with the
  // usual 95 %-efficiency tuning constants.
  if (options.loss != FitLoss::kL2) {
    std::vector<double> abs_res(n);
    for (long i = 0; i < n; ++i) abs_res[i] = std::fabs(linear->residuals(i));
    double sigma = 1.4826 * median(abs_res);
    if (!(sigma > 0)) sigma = linear->resid_sd > 0 ? linear->resid_sd : 1e-9;
    out.loss_scale = (options.loss == FitLoss::kHuber ? 1.345 : 2.385) * sigma;
  }

  const std::vector<double> unit(n, 1.0);
  ceres::Problem::Options problem_options;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  std::unique_ptr<ceres::LossFunction> loss;
  if (options.loss == FitLoss::kHuber)
    loss = std::make_unique<ceres::HuberLoss>(out.loss_scale);
  if (options.loss == FitLoss::kCauchy)
    loss = std::make_unique<ceres::CauchyLoss>(out.loss_scale);
  {
    ceres::Problem problem(problem_options);
    add_residuals(problem, params, alpha, delta, unit, options.offset,
                  loss.get());
    ceres::Solver::Options solver;
    solver.linear_solver_type = ceres::DENSE_QR;
    solver.function_tolerance = 1e-15;
    solver.gradient_tolerance = 1e-15;
    solver.parameter_tolerance = 1e-14;
    solver.max_num_iterations = 200;
    solver.logging_type = ceres::SILENT;
    solver.num_threads = 1;  // deterministic bytes
    ceres::Solver::Summary summary;
    ceres::Solve(solver, &problem, &summary);
    if (!summary.IsSolutionUsable())
      throw std::invalid_argument("Ceres found no solution: " +
                                  summary.message);
  }
  // A >= 0 and phi in (-180, 180]: one of the two equivalent solutions.
  if (params.amplitude < 0) {
    params.amplitude = -params.amplitude;
    params.phase += M_PI;
  }
  params.phase = std::remainder(params.phase, 2 * M_PI);
  if (params.phase <= -M_PI) params.phase += 2 * M_PI;

  // A = 0 (e.g. delta the same at every angle) leaves phi free: say so
  // here rather than through Ceres's rank-deficiency log.
  double largest = 0;
  for (double d : delta) largest = std::max(largest, std::fabs(d));
  if (!(params.amplitude > 1e-9 * largest)) {
    throw std::invalid_argument(
        "the fitted amplitude is 0: the phase (best alpha) is not "
        "identifiable");
  }

  std::vector<double> residuals(n), weights(n);
  double weighted_rss = 0, rss = 0;
  for (long i = 0; i < n; ++i) {
    residuals[i] = params.amplitude * std::cos(alpha[i] - params.phase) +
                   params.constant - delta[i];
    weights[i] = robust_weight(options.loss, residuals[i], out.loss_scale);
    weighted_rss += weights[i] * residuals[i] * residuals[i];
    rss += residuals[i] * residuals[i];
  }
  // Covariance of the weighted least-squares problem at the solution (for
  // l2 all weights are 1): ceres::Covariance gives (J'WJ)^-1 for unit
  // residual variance; scale by s^2 = sum w r^2 / (n - p).
  const double s2 = weighted_rss / (n - p);
  Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(p, p);
  {
    ceres::Problem problem(problem_options);
    Params at = params;
    add_residuals(problem, at, alpha, delta, weights, options.offset, nullptr);
    ceres::Covariance::Options copt;
    copt.algorithm_type = ceres::DENSE_SVD;
    copt.null_space_rank = 0;
    copt.min_reciprocal_condition_number = 1e-14;
    copt.num_threads = 1;
    ceres::Covariance covariance(copt);
    std::vector<const double*> blocks{&at.amplitude, &at.phase};
    if (options.offset) blocks.push_back(&at.constant);
    if (!covariance.Compute(blocks, &problem)) {
      throw std::invalid_argument(
          "the covariance of amplitude and phase is singular (e.g. "
          "amplitude 0 makes the phase unidentifiable)");
    }
    for (long i = 0; i < p; ++i) {
      for (long j = 0; j < p; ++j) {
        double v = 0;
        covariance.GetCovarianceBlock(blocks[i], blocks[j], &v);
        cov(i, j) = v * s2;
      }
    }
  }
  // Report the phase (and its covariance) in degrees.
  Eigen::VectorXd scale = Eigen::VectorXd::Ones(p);
  scale(1) = 1 / kDeg;
  cov = scale.asDiagonal() * cov * scale.asDiagonal();

  LawFit& f = out.fit;
  f.n = n;
  f.dof = n - p;
  f.covariance = cov;
  f.t_quantile = student_t_quantile(0.975, static_cast<double>(f.dof));
  f.resid_sd = std::sqrt(rss / f.dof);
  const double tss = (target.array() - target.mean()).square().sum();
  f.r2 = tss > 0 ? 1 - rss / tss : std::nan("");
  const std::vector<std::pair<std::string, double>> values{
      {"amplitude", params.amplitude},
      {"phase_deg", params.phase / kDeg},
      {"offset", params.constant}};
  for (long k = 0; k < p; ++k) {
    const double se = std::sqrt(cov(k, k));
    f.params.push_back({values[k].first, values[k].second, se,
                        values[k].second - f.t_quantile * se,
                        values[k].second + f.t_quantile * se});
  }
  f.x = alpha_d;
  f.y = delta;
  f.residuals.resize(n);
  for (long i = 0; i < n; ++i) f.residuals[i] = -residuals[i];
  return out;
}

double direction_law(const LawFit& fit, double alpha_deg) {
  double v =
      fit.params[0].value * std::cos((alpha_deg - fit.params[1].value) * kDeg);
  if (fit.params.size() > 2) v += fit.params[2].value;
  return v;
}

double direction_band(const LawFit& fit, double alpha_deg) {
  const double a = fit.params[0].value;
  const double arg = (alpha_deg - fit.params[1].value) * kDeg;
  Eigen::VectorXd g(fit.params.size());
  g(0) = std::cos(arg);
  g(1) = a * std::sin(arg) * kDeg;  // d/d phase_deg
  if (g.size() > 2) g(2) = 1;
  return fit.t_quantile * std::sqrt(std::max(0.0, g.dot(fit.covariance * g)));
}

}  // namespace pushlab
