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
double incumbent_of(const Eigen::VectorXd& mean,
                    const Eigen::VectorXd& variance,
                    const std::vector<size_t>& pushed, AcquisitionRule rule) {
  double best = -INFINITY, incumbent = 0;
  for (size_t i : pushed) {
    const auto k = static_cast<Eigen::Index>(i);
    const double score = rule == AcquisitionRule::kAugmentedExpectedImprovement
                             ? mean[k] - std::sqrt(variance[k])
                             : mean[k];
    if (score > best) best = score, incumbent = mean[k];
  }
  return incumbent;
}

// The posterior at the lattice's cells followed by the pushed inputs that
// are not cells, and which of those columns were pushed.
struct EvaluationSet {
  Eigen::MatrixXd inputs;
  std::vector<size_t> pushed;
};

EvaluationSet evaluation_set(const GaussianProcess& gp,
                             const DirectionLattice& lattice,
                             bool use_distance) {
  const Eigen::MatrixXd cells = lattice_inputs(lattice, use_distance);
  const Eigen::MatrixXd& data = gp.data().inputs;
  EvaluationSet e;
  std::vector<Eigen::Index> off;
  for (Eigen::Index i = 0; i < data.rows(); ++i) {
    const Eigen::Vector3d c = use_distance
                                  ? Eigen::Vector3d(data.row(i).transpose())
                                  : Eigen::Vector3d(data(i, 0), data(i, 1),
                                                    lattice.distances.front());
    const auto cell = lattice.find(c[0], c[1], c[2]);
    if (cell) {
      e.pushed.push_back(*cell);
    } else {
      e.pushed.push_back(static_cast<size_t>(cells.rows()) + off.size());
      off.push_back(i);
    }
  }
  e.inputs.resize(cells.rows() + static_cast<Eigen::Index>(off.size()),
                  cells.cols());
  e.inputs.topRows(cells.rows()) = cells;
  for (size_t k = 0; k < off.size(); ++k)
    e.inputs.row(cells.rows() + static_cast<Eigen::Index>(k)) =
        data.row(off[k]);
  return e;
}

// Draws of the GP over every cell: where their maximum falls.
void add_best_interval(BelievedBest& best, const GaussianProcess& gp,
                       const GaussianProcess::Posterior& post,
                       const Eigen::MatrixXd& cells,
                       const DirectionLattice& lattice,
                       const SearchSettings& s) {
  const Eigen::Index t = cells.rows();
  const Eigen::MatrixXd v = post.whitened.leftCols(t);
  Eigen::MatrixXd cov = -(v.transpose() * v);
  for (Eigen::Index j = 0; j < t; ++j)
    for (Eigen::Index i = 0; i <= j; ++i) {
      cov(i, j) += gp.prior_covariance(cells.row(i).transpose(),
                                       cells.row(j).transpose());
      cov(j, i) = cov(i, j);
    }
  const double scale =
      gp.hyperparameters().signal_sd * gp.hyperparameters().signal_sd;
  Eigen::LLT<Eigen::MatrixXd> llt;
  // The posterior of nearby cells is nearly singular: a growing jitter.
  for (double jitter = 1e-10; jitter < 1; jitter *= 10) {
    llt.compute(cov + jitter * scale * Eigen::MatrixXd::Identity(t, t));
    if (llt.info() == Eigen::Success) break;
  }
  if (llt.info() != Eigen::Success) return;
  Rng rng(s.seed);
  Eigen::MatrixXd z(t, s.best_draws);
  for (Eigen::Index j = 0; j < z.cols(); ++j)
    for (Eigen::Index i = 0; i < z.rows(); ++i) z(i, j) = rng.normal();
  const Eigen::MatrixXd draws =
      (llt.matrixL() * z).colwise() + post.mean.head(t);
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

// The kriging believer's batch: each pick is answered by its posterior
// mean, which leaves every mean as it is and lowers the variances by the
// rank-one update of one more push (noise sigma_n^2) there; the picked cell
// joins the incumbent's pushed inputs.
void pick_batch(DirectionSearch& search, const GaussianProcess::Posterior& post,
                const EvaluationSet& e, const DirectionLattice& lattice,
                const SearchSettings& s) {
  const GaussianProcess& gp = search.gp;
  const double noise_sd = gp.hyperparameters().noise_sd;
  const auto t = static_cast<Eigen::Index>(lattice.size());
  Eigen::VectorXd variance = post.variance;
  std::vector<size_t> pushed = e.pushed;
  std::vector<Eigen::VectorXd> updates;  // s_k / sqrt(d_k), over all columns
  std::vector<bool> chosen(lattice.size(), false);
  for (int b = 0; b < s.batch && b < static_cast<int>(t); ++b) {
    const double incumbent = incumbent_of(post.mean, variance, pushed, s.rule);
    if (b == 0) search.incumbent = incumbent;
    std::optional<size_t> pick;
    double best_value = -INFINITY;
    for (size_t c = 0; c < lattice.size(); ++c) {
      const auto i = static_cast<Eigen::Index>(c);
      const double sd = std::sqrt(variance[i]);
      const double a = acquisition(s, post.mean[i], sd, incumbent, noise_sd);
      if (b == 0)
        search.cells[c] = {post.mean[i], sd, a, search.cells[c].pushes};
      // Ties go to the first cell in the lattice's order.
      if (!chosen[c] && a > best_value) best_value = a, pick = c;
    }
    const auto p = static_cast<Eigen::Index>(*pick);
    chosen[*pick] = true;
    search.suggestions.push_back(
        {*pick, post.mean[p], std::sqrt(variance[p]), best_value});
    if (b + 1 >= s.batch) break;
    // Column p of the current posterior covariance.
    Eigen::VectorXd column =
        -(post.whitened.transpose() * post.whitened.col(p));
    for (Eigen::Index j = 0; j < column.size(); ++j)
      column[j] += gp.prior_covariance(e.inputs.row(j).transpose(),
                                       e.inputs.row(p).transpose());
    for (const Eigen::VectorXd& u : updates) column -= u * u[p];
    const double d = variance[p] + noise_sd * noise_sd;
    updates.push_back(column / std::sqrt(d));
    variance = (variance - updates.back().cwiseAbs2()).cwiseMax(0.0);
    pushed.push_back(*pick);
  }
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
  search.cells.resize(lattice.size());
  for (Eigen::Index i = 0; i < obs.commands.rows(); ++i) {
    const auto c = lattice.find(obs.commands(i, 0), obs.commands(i, 1),
                                obs.commands(i, 2));
    if (c) ++search.cells[*c].pushes;
  }
  const EvaluationSet e = evaluation_set(search.gp, lattice, use_distance);
  const GaussianProcess::Posterior post = search.gp.posterior_at(e.inputs);
  pick_batch(search, post, e, lattice, s);
  Eigen::Index best = 0;
  post.mean.head(static_cast<Eigen::Index>(lattice.size())).maxCoeff(&best);
  search.best.cell = static_cast<size_t>(best);
  search.best.mean = search.cells[search.best.cell].mean;
  search.best.sd = search.cells[search.best.cell].sd;
  if (s.best_draws > 0) {
    add_best_interval(
        search.best, search.gp, post,
        e.inputs.topRows(static_cast<Eigen::Index>(lattice.size())), lattice,
        s);
  }
  return search;
}

}  // namespace pushlab
