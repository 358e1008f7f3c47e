#include "pushlab/models/direction_fit.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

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

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

// Ceres's rho'(r^2) for its Huber and Cauchy losses: the IRLS weight of a
// residual at the robust solution.
double robust_weight(FitLoss loss, double residual, double scale) {
  switch (loss) {
    case FitLoss::kHuber:
      return std::fabs(residual) <= scale ? 1.0 : scale / std::fabs(residual);
    case FitLoss::kCauchy:
      return 1.0 / (1.0 + (residual / scale) * (residual / scale));
    default:
      return 1.0;
  }
}

// Tuning of the fit, kept apart from the code that uses it.
// Robust scale: 1.4826 MAD of the linear fit's residuals estimates sigma for
// normal errors; the usual 95 %-efficiency tuning constants of Huber and
// Cauchy multiply it. kTinySigma stands in when every residual is 0.
constexpr double kMadToSigma = 1.4826;
constexpr double kHuberTuning = 1.345;
constexpr double kCauchyTuning = 2.385;
constexpr double kTinySigma = 1e-9;
// Ceres: tolerances tight enough that the solution is converged to the
// printed digits, and a cap far above what these two or three parameters
// need.
constexpr double kFunctionTolerance = 1e-15;
constexpr double kGradientTolerance = 1e-15;
constexpr double kParameterTolerance = 1e-14;
constexpr int kMaxIterations = 200;
constexpr double kMinReciprocalCondition = 1e-14;
// An amplitude below this fraction of the largest |delta| is 0.
constexpr double kZeroAmplitude = 1e-9;

struct Params {
  double amplitude = 0, phase = 0, constant = 0;
};

void add_residuals(ceres::Problem& problem, Params& params,
                   const std::vector<double>& alpha,
                   const std::vector<double>& delta,
                   const std::vector<double>& weights, bool offset,
                   ceres::LossFunction* loss_for_each) {
  for (size_t i = 0; i < alpha.size(); ++i) {
    auto* cost = new ceres::AutoDiffCostFunction<DirectionResidual, 1, 1, 1, 1>(
        new DirectionResidual{alpha[i], delta[i], std::sqrt(weights[i]),
                              offset});
    problem.AddResidualBlock(cost, loss_for_each, &params.amplitude,
                             &params.phase, &params.constant);
  }
  if (!offset) problem.SetParameterBlockConstant(&params.constant);
}

// The pushes with both angles: alpha in rad and deg, delta in deg, and the
// distinct angles (mod 360).
struct Points {
  std::vector<double> alpha, delta, alpha_deg;
  std::set<double> distinct;
  long left_out = 0;
};

Points usable_points(const std::vector<double>& alpha_deg,
                     const std::vector<double>& delta_deg) {
  Points points;
  for (size_t i = 0; i < alpha_deg.size(); ++i) {
    if (std::isnan(alpha_deg[i]) || std::isnan(delta_deg[i])) {
      ++points.left_out;
      continue;
    }
    points.alpha_deg.push_back(alpha_deg[i]);
    points.alpha.push_back(alpha_deg[i] * kDeg);
    points.delta.push_back(delta_deg[i]);
    points.distinct.insert(std::remainder(alpha_deg[i], 360.0));
  }
  return points;
}

void require_identifiable(const std::set<double>& distinct, long param_count) {
  if (static_cast<long>(distinct.size()) < param_count) {
    throw std::invalid_argument(
        distinct.size() == 1 ? "every push has the same alpha_deg (" +
                                   std::to_string(*distinct.begin()) +
                                   "): amplitude and phase are not identifiable"
                             : "only " + std::to_string(distinct.size()) +
                                   " distinct alpha_deg values for " +
                                   std::to_string(param_count) +
                                   " parameters: not identifiable");
  }
}

// The closed-form start: delta = c cos(alpha) + s sin(alpha) [+ k] is
// linear, with A = |(c, s)| and phi = atan2(s, c). It also reports
// too few points for an uncertainty.
LinearFit linear_start(const Points& points, const Eigen::VectorXd& target,
                       bool offset) {
  const long n = static_cast<long>(points.alpha.size());
  Eigen::MatrixXd design(n, offset ? 3 : 2);
  for (long i = 0; i < n; ++i) {
    design(i, 0) = std::cos(points.alpha[i]);
    design(i, 1) = std::sin(points.alpha[i]);
    if (offset) design(i, 2) = 1;
  }
  DesignProblem problem_text;
  const auto linear = fit_linear(
      design, target, {"cos alpha", "sin alpha", "offset"}, &problem_text);
  if (!linear) throw std::invalid_argument(problem_text.what);
  return *linear;
}

// The Huber/Cauchy scale a from the linear fit's residuals; 0 for l2.
double robust_scale(FitLoss loss, const LinearFit& linear) {
  if (loss == FitLoss::kL2) return 0;
  const long n = linear.residuals.size();
  std::vector<double> abs_res(n);
  for (long i = 0; i < n; ++i) abs_res[i] = std::fabs(linear.residuals(i));
  double sigma = kMadToSigma * median(abs_res);
  if (!(sigma > 0)) sigma = linear.resid_sd > 0 ? linear.resid_sd : kTinySigma;
  return (loss == FitLoss::kHuber ? kHuberTuning : kCauchyTuning) * sigma;
}

ceres::Problem::Options problem_options() {
  ceres::Problem::Options options;
  options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  return options;
}

// Ceres from the start in `params`, with the robust loss of scale a; then
// A >= 0 and phi in (-180, 180]: one of the two equivalent solutions.
void solve(const Points& points, const DirectionOptions& options,
           double loss_scale, Params& params) {
  const size_t n = points.alpha.size();
  const std::vector<double> unit(n, 1.0);
  std::unique_ptr<ceres::LossFunction> loss;
  if (options.loss == FitLoss::kHuber)
    loss = std::make_unique<ceres::HuberLoss>(loss_scale);
  if (options.loss == FitLoss::kCauchy)
    loss = std::make_unique<ceres::CauchyLoss>(loss_scale);
  {
    ceres::Problem problem(problem_options());
    add_residuals(problem, params, points.alpha, points.delta, unit,
                  options.offset, loss.get());
    ceres::Solver::Options solver;
    solver.linear_solver_type = ceres::DENSE_QR;
    solver.function_tolerance = kFunctionTolerance;
    solver.gradient_tolerance = kGradientTolerance;
    solver.parameter_tolerance = kParameterTolerance;
    solver.max_num_iterations = kMaxIterations;
    solver.logging_type = ceres::SILENT;
    solver.num_threads = 1;  // deterministic bytes
    ceres::Solver::Summary summary;
    ceres::Solve(solver, &problem, &summary);
    if (!summary.IsSolutionUsable())
      throw std::invalid_argument("Ceres found no solution: " +
                                  summary.message);
  }
  if (params.amplitude < 0) {
    params.amplitude = -params.amplitude;
    params.phase += M_PI;
  }
  params.phase = std::remainder(params.phase, 2 * M_PI);
  if (params.phase <= -M_PI) params.phase += 2 * M_PI;
}

// A = 0 (e.g. delta the same at every angle) leaves phi free: say so
// here rather than through Ceres's rank-deficiency log.
void require_amplitude(const Params& params, const std::vector<double>& delta) {
  double largest = 0;
  for (double d : delta) largest = std::max(largest, std::fabs(d));
  if (!(params.amplitude > kZeroAmplitude * largest)) {
    throw std::invalid_argument(
        "the fitted amplitude is 0: the phase (best alpha) is not "
        "identifiable");
  }
}

// Residuals model - delta at the solution, their IRLS weights and sums.
struct Residuals {
  std::vector<double> value, weight;
  double weighted_rss = 0, rss = 0;
};

Residuals residuals_at(const Params& params, const Points& points, FitLoss loss,
                       double loss_scale) {
  const size_t n = points.alpha.size();
  Residuals r;
  r.value.resize(n);
  r.weight.resize(n);
  for (size_t i = 0; i < n; ++i) {
    r.value[i] = params.amplitude * std::cos(points.alpha[i] - params.phase) +
                 params.constant - points.delta[i];
    r.weight[i] = robust_weight(loss, r.value[i], loss_scale);
    r.weighted_rss += r.weight[i] * r.value[i] * r.value[i];
    r.rss += r.value[i] * r.value[i];
  }
  return r;
}

// Covariance of the weighted least-squares problem at the solution (for
// l2 all weights are 1): ceres::Covariance gives (J'WJ)^-1 for unit
// residual variance; scale by s^2 = sum w r^2 / (n - p). The phase (and its
// covariance) is reported in degrees.
Eigen::MatrixXd covariance_at(const Params& params, const Points& points,
                              const Residuals& residuals, bool offset,
                              long param_count) {
  const long n = static_cast<long>(points.alpha.size());
  const double s2 = residuals.weighted_rss / (n - param_count);
  Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(param_count, param_count);
  {
    ceres::Problem problem(problem_options());
    Params at = params;
    add_residuals(problem, at, points.alpha, points.delta, residuals.weight,
                  offset, nullptr);
    ceres::Covariance::Options copt;
    copt.algorithm_type = ceres::DENSE_SVD;
    copt.null_space_rank = 0;
    copt.min_reciprocal_condition_number = kMinReciprocalCondition;
    copt.num_threads = 1;
    ceres::Covariance covariance(copt);
    std::vector<const double*> blocks{&at.amplitude, &at.phase};
    if (offset) blocks.push_back(&at.constant);
    if (!covariance.Compute(blocks, &problem)) {
      throw std::invalid_argument(
          "the covariance of amplitude and phase is singular (e.g. "
          "amplitude 0 makes the phase unidentifiable)");
    }
    for (long i = 0; i < param_count; ++i) {
      for (long j = 0; j < param_count; ++j) {
        double v = 0;
        covariance.GetCovarianceBlock(blocks[i], blocks[j], &v);
        cov(i, j) = v * s2;
      }
    }
  }
  Eigen::VectorXd scale = Eigen::VectorXd::Ones(param_count);
  scale(1) = 1 / kDeg;
  return scale.asDiagonal() * cov * scale.asDiagonal();
}

// The LawFit: parameters with t intervals, goodness of fit and the points.
LawFit law_fit(const Params& params, const Points& points,
               const Eigen::VectorXd& target, const Residuals& residuals,
               const Eigen::MatrixXd& cov, long param_count) {
  const long n = static_cast<long>(points.alpha.size());
  LawFit f;
  f.n = n;
  f.dof = n - param_count;
  f.covariance = cov;
  f.t_quantile = student_t_quantile(0.975, static_cast<double>(f.dof));
  f.resid_sd = std::sqrt(residuals.rss / f.dof);
  const double tss = (target.array() - target.mean()).square().sum();
  f.r2 = tss > 0 ? 1 - residuals.rss / tss : std::nan("");
  const std::vector<std::pair<std::string, double>> values{
      {"amplitude", params.amplitude},
      {"phase_deg", params.phase / kDeg},
      {"offset", params.constant}};
  for (long k = 0; k < param_count; ++k) {
    const double se = std::sqrt(cov(k, k));
    f.params.push_back({values[k].first, values[k].second, se,
                        values[k].second - f.t_quantile * se,
                        values[k].second + f.t_quantile * se});
  }
  f.x = points.alpha_deg;
  f.y = points.delta;
  f.residuals.resize(n);
  for (long i = 0; i < n; ++i) f.residuals[i] = -residuals.value[i];
  return f;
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
  const Points points = usable_points(alpha_deg, delta_deg);
  out.left_out = points.left_out;
  const long n = static_cast<long>(points.alpha.size());
  const long p = options.offset ? 3 : 2;
  require_identifiable(points.distinct, p);
  Eigen::VectorXd target(n);
  for (long i = 0; i < n; ++i) target(i) = points.delta[i];
  const LinearFit linear = linear_start(points, target, options.offset);
  Params params;
  params.amplitude = std::hypot(linear.beta(0), linear.beta(1));
  params.phase = std::atan2(linear.beta(1), linear.beta(0));
  params.constant = options.offset ? linear.beta(2) : 0;
  out.loss_scale = robust_scale(options.loss, linear);

  solve(points, options, out.loss_scale, params);
  require_amplitude(params, points.delta);
  const Residuals residuals =
      residuals_at(params, points, options.loss, out.loss_scale);
  const Eigen::MatrixXd cov =
      covariance_at(params, points, residuals, options.offset, p);
  out.fit = law_fit(params, points, target, residuals, cov, p);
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
