#include "pushlab/rewards/direction_search.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <set>

#include "pushlab/stats/acquisition.h"
#include "pushlab/stats/resampling.h"
#include "pushlab/stats/rng.h"

namespace pushlab {
namespace {

// The smallest difference between distinct values, and their span.
std::array<double, 2> step_and_span(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  values.erase(std::unique(values.begin(), values.end()), values.end());
  double step = INFINITY;
  for (size_t i = 1; i < values.size(); ++i)
    step = std::min(step, values[i] - values[i - 1]);
  const double span = values.empty() ? 0 : values.back() - values.front();
  return {step, span};
}

// Length scales from one lattice step (a reward that changes within less
// than a cell is beyond what the grid resolves) to twice the span (a
// search over a range assumes the reward varies over it: a longer scale
// would let a few pushes declare an axis irrelevant).
GpFitOptions fit_options(const SearchObservations& obs,
                         const DirectionLattice& lattice, bool use_distance,
                         int evaluations) {
  const int d = use_distance ? 3 : 2;
  GpFitOptions o;
  o.length_lower.resize(d);
  o.length_upper.resize(d);
  const std::vector<double>* axes[] = {&lattice.thetas, &lattice.alphas,
                                       &lattice.distances};
  for (int k = 0; k < d; ++k) {
    std::vector<double> values = *axes[k];
    for (Eigen::Index i = 0; i < obs.commands.rows(); ++i)
      values.push_back(obs.commands(i, k));
    auto [step, span] = step_and_span(values);
    if (!std::isfinite(step)) step = 1;
    o.length_lower[k] = step;
    o.length_upper[k] = std::max(2 * span, 2 * step);
  }
  o.evaluations_per_start = evaluations;
  return o;
}

Eigen::MatrixXd lattice_inputs(const DirectionLattice& lattice,
                               bool use_distance) {
  Eigen::MatrixXd x(static_cast<Eigen::Index>(lattice.size()),
                    use_distance ? 3 : 2);
  for (size_t c = 0; c < lattice.size(); ++c)
    x.row(static_cast<Eigen::Index>(c)) =
        search_input(lattice.command(c), use_distance).transpose();
  return x;
}

double acquisition(const SearchSettings& s, double mean, double sd,
                   double incumbent, double noise_sd) {
  switch (s.rule) {
    case AcquisitionRule::kExpectedImprovement:
      return expected_improvement(mean, sd, incumbent, s.xi);
    case AcquisitionRule::kAugmentedExpectedImprovement:
      return augmented_expected_improvement(mean, sd, incumbent, s.xi,
                                            noise_sd);
    default:
      return upper_confidence_bound(mean, sd, s.kappa);
  }
}

// EI's incumbent: the largest posterior mean at the inputs pushed so far;
// AEI's: the mean at the pushed input with the largest mean - sd (Huang et
// al.'s "effective best solution").
double incumbent_of(const GaussianProcess& gp, AcquisitionRule rule) {
  const GaussianProcess::Predictions p = gp.predict_all(gp.data().inputs);
  if (rule != AcquisitionRule::kAugmentedExpectedImprovement)
    return p.mean.maxCoeff();
  Eigen::Index best = 0;
  (p.mean - p.variance.cwiseSqrt()).maxCoeff(&best);
  return p.mean[best];
}

// Draws of the GP over every cell: where their maximum falls.
void add_best_interval(BelievedBest& best, const GaussianProcess& gp,
                       const Eigen::MatrixXd& inputs,
                       const Eigen::VectorXd& mean,
                       const DirectionLattice& lattice,
                       const SearchSettings& s) {
  Eigen::MatrixXd cov = gp.posterior_covariance(inputs);
  const double scale =
      gp.hyperparameters().signal_sd * gp.hyperparameters().signal_sd;
  Eigen::LLT<Eigen::MatrixXd> llt;
  // The posterior of nearby cells is nearly singular: a growing jitter.
  for (double jitter = 1e-10; jitter < 1; jitter *= 10) {
    llt.compute(cov + jitter * scale *
                          Eigen::MatrixXd::Identity(cov.rows(), cov.cols()));
    if (llt.info() == Eigen::Success) break;
  }
  if (llt.info() != Eigen::Success) return;
  Rng rng(s.seed);
  Eigen::MatrixXd z(cov.rows(), s.best_draws);
  for (Eigen::Index j = 0; j < z.cols(); ++j)
    for (Eigen::Index i = 0; i < z.rows(); ++i) z(i, j) = rng.normal();
  const Eigen::MatrixXd draws = (llt.matrixL() * z).colwise() + mean;
  std::array<std::vector<double>, 3> where;
  long same = 0;
  for (Eigen::Index j = 0; j < draws.cols(); ++j) {
    Eigen::Index arg = 0;
    draws.col(j).maxCoeff(&arg);
    same += static_cast<size_t>(arg) == best.cell;
    const Eigen::Vector3d c = lattice.command(static_cast<size_t>(arg));
    for (int k = 0; k < 3; ++k) where[k].push_back(c[k]);
  }
  best.probability =
      static_cast<double>(same) / static_cast<double>(s.best_draws);
  std::array<std::array<double, 2>, 3> interval{};
  for (int k = 0; k < 3; ++k)
    interval[k] = {percentile(where[k], 0.025), percentile(where[k], 0.975)};
  best.interval = interval;
}

}  // namespace

const char* acquisition_key(AcquisitionRule rule) {
  static const char* keys[] = {"ei", "aei", "ucb"};
  return keys[static_cast<int>(rule)];
}

std::optional<AcquisitionRule> acquisition_rule(const std::string& key) {
  for (AcquisitionRule r : {AcquisitionRule::kExpectedImprovement,
                            AcquisitionRule::kAugmentedExpectedImprovement,
                            AcquisitionRule::kUpperConfidenceBound}) {
    if (key == acquisition_key(r)) return r;
  }
  return std::nullopt;
}

Eigen::VectorXd search_input(const Eigen::Vector3d& command,
                             bool use_distance) {
  return use_distance ? Eigen::VectorXd(command)
                      : Eigen::VectorXd(command.head<2>());
}

SearchObservations reward_observations(const std::vector<PushRow>& rows,
                                       const RewardSettings& settings,
                                       RewardKind kind, long* left_out) {
  std::vector<std::pair<Eigen::Vector3d, double>> kept;
  for (const PushRow& r : rows) {
    const auto value = reward_value(push_rewards(r, settings), kind);
    if (value)
      kept.push_back({{r.theta_deg, r.alpha_deg, r.distance_mm}, *value});
  }
  if (left_out) *left_out = static_cast<long>(rows.size() - kept.size());
  SearchObservations o;
  o.commands.resize(static_cast<Eigen::Index>(kept.size()), 3);
  o.rewards.resize(static_cast<Eigen::Index>(kept.size()));
  for (size_t i = 0; i < kept.size(); ++i) {
    o.commands.row(static_cast<Eigen::Index>(i)) = kept[i].first.transpose();
    o.rewards[static_cast<Eigen::Index>(i)] = kept[i].second;
  }
  return o;
}

DirectionSearch search_directions(const SearchObservations& obs,
                                  const DirectionLattice& lattice,
                                  const SearchSettings& s,
                                  const std::vector<GpHyperparameters>& warm) {
  std::set<double> observed_distances;
  for (Eigen::Index i = 0; i < obs.commands.rows(); ++i)
    observed_distances.insert(obs.commands(i, 2));
  const bool use_distance = s.use_distance.value_or(
      lattice.distances.size() > 1 || observed_distances.size() > 1);
  Eigen::MatrixXd inputs(obs.commands.rows(), use_distance ? 3 : 2);
  for (Eigen::Index i = 0; i < inputs.rows(); ++i)
    inputs.row(i) =
        search_input(obs.commands.row(i).transpose(), use_distance).transpose();
  GpFitOptions options =
      fit_options(obs, lattice, use_distance, s.fit_evaluations);
  options.warm_starts = warm;
  DirectionSearch search{
      fit_gaussian_process(aggregate_observations(inputs, obs.rewards),
                           options),
      use_distance,
      0,
      {},
      {},
      {}};
  const Eigen::MatrixXd cells = lattice_inputs(lattice, use_distance);
  search.cells.resize(lattice.size());
  for (Eigen::Index i = 0; i < obs.commands.rows(); ++i) {
    const auto c = lattice.find(obs.commands(i, 0), obs.commands(i, 1),
                                obs.commands(i, 2));
    if (c) ++search.cells[*c].pushes;
  }
  GaussianProcess gp = search.gp;
  std::vector<bool> chosen(lattice.size(), false);
  for (int b = 0; b < s.batch && b < static_cast<int>(lattice.size()); ++b) {
    const GaussianProcess::Predictions p = gp.predict_all(cells);
    const double incumbent = incumbent_of(gp, s.rule);
    const double noise_sd = gp.hyperparameters().noise_sd;
    if (b == 0) search.incumbent = incumbent;
    std::optional<size_t> pick;
    double best_value = -INFINITY;
    for (size_t c = 0; c < lattice.size(); ++c) {
      const auto i = static_cast<Eigen::Index>(c);
      const double sd = std::sqrt(p.variance[i]);
      const double a = acquisition(s, p.mean[i], sd, incumbent, noise_sd);
      if (b == 0) search.cells[c] = {p.mean[i], sd, a, search.cells[c].pushes};
      // Ties go to the first cell in the lattice's order.
      if (!chosen[c] && a > best_value) {
        best_value = a;
        pick = c;
      }
    }
    const auto i = static_cast<Eigen::Index>(*pick);
    chosen[*pick] = true;
    search.suggestions.push_back(
        {*pick, p.mean[i], std::sqrt(p.variance[i]), best_value});
    // Kriging believer: the next pick sees this one answered by its mean.
    if (b + 1 < s.batch)
      gp = gp.with_observation(cells.row(i).transpose(), p.mean[i]);
  }
  Eigen::VectorXd mean(static_cast<Eigen::Index>(lattice.size()));
  for (size_t c = 0; c < lattice.size(); ++c)
    mean[static_cast<Eigen::Index>(c)] = search.cells[c].mean;
  Eigen::Index best = 0;
  mean.maxCoeff(&best);
  search.best.cell = static_cast<size_t>(best);
  search.best.mean = search.cells[search.best.cell].mean;
  search.best.sd = search.cells[search.best.cell].sd;
  if (s.best_draws > 0)
    add_best_interval(search.best, search.gp, cells, mean, lattice, s);
  return search;
}

}  // namespace pushlab
