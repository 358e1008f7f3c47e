#include "pushlab/rewards/direction_search.h"

#include <tbb/parallel_for.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <set>

#include "pushlab/rewards/feature_reward.h"
#include "pushlab/rewards/push_rewards.h"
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

// The reward's posterior at every column of the evaluation set, from each
// GP's posterior mean and (current) variance there.
struct ColumnScores {
  Eigen::VectorXd mean, sd, push_sd;
  std::vector<RewardPosterior> draws;  // features surrogate
};

ColumnScores score_columns(const DirectionSearch& search,
                           const std::vector<GaussianProcess::Posterior>& post,
                           const std::vector<Eigen::VectorXd>& variance) {
  const Eigen::Index t = post.front().mean.size();
  ColumnScores c;
  if (search.surrogate == SurrogateKind::kReward) {
    c.mean = post.front().mean;
    c.sd = variance.front().cwiseSqrt();
    c.push_sd = Eigen::VectorXd::Constant(
        t, search.gps.front().hyperparameters().noise_sd);
    return c;
  }
  const auto f = static_cast<Eigen::Index>(search.gps.size());
  Eigen::VectorXd noise_sd(f);
  for (Eigen::Index i = 0; i < f; ++i)
    noise_sd[i] = search.gps[static_cast<size_t>(i)].hyperparameters().noise_sd;
  c.mean.resize(t);
  c.sd.resize(t);
  c.push_sd.resize(t);
  c.draws.resize(static_cast<size_t>(t));
  // Columns are independent: in parallel, each in its slot.
  tbb::parallel_for(Eigen::Index{0}, t, [&](Eigen::Index j) {
    Eigen::VectorXd mean(f), sd(f);
    for (Eigen::Index i = 0; i < f; ++i) {
      mean[i] = post[static_cast<size_t>(i)].mean[j];
      sd[i] = std::sqrt(variance[static_cast<size_t>(i)][j]);
    }
    RewardPosterior& d = c.draws[static_cast<size_t>(j)];
    d = reward_posterior(mean, sd, noise_sd, search.draws,
                         search.reward_of_features);
    c.mean[j] = d.mean;
    c.sd[j] = d.sd;
    c.push_sd[j] = d.push_sd;
  });
  return c;
}

// The acquisition at column j: in closed form for the reward surrogate's
// normal posterior, EI by Monte Carlo over the latent draws for the
// features one (AEI's noise: one push's scatter of the reward there).
double acquisition(const SearchSettings& s, const ColumnScores& c,
                   Eigen::Index j, double incumbent) {
  if (s.rule == AcquisitionRule::kUpperConfidenceBound)
    return upper_confidence_bound(c.mean[j], c.sd[j], s.kappa);
  const bool aei = s.rule == AcquisitionRule::kAugmentedExpectedImprovement;
  if (c.draws.empty()) {
    return aei ? augmented_expected_improvement(c.mean[j], c.sd[j], incumbent,
                                                s.xi, c.push_sd[j])
               : expected_improvement(c.mean[j], c.sd[j], incumbent, s.xi);
  }
  const double ei = monte_carlo_improvement(c.draws[static_cast<size_t>(j)],
                                            incumbent + s.xi);
  if (!aei || !(c.push_sd[j] > 0)) return ei;
  const double sd = c.sd[j], noise = c.push_sd[j];
  return ei * (1 - noise / std::sqrt(sd * sd + noise * noise));
}

// EI's incumbent: the largest posterior mean at the inputs pushed so far;
// AEI's: the mean at the pushed input with the largest mean - sd (Huang et
// al.'s "effective best solution").
double incumbent_of(const Eigen::VectorXd& mean, const Eigen::VectorXd& sd,
                    const std::vector<size_t>& pushed, AcquisitionRule rule) {
  double best = -INFINITY, incumbent = 0;
  for (size_t i : pushed) {
    const auto k = static_cast<Eigen::Index>(i);
    const double score = rule == AcquisitionRule::kAugmentedExpectedImprovement
                             ? mean[k] - sd[k]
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

// The believed best's interval integrates one push's noise over 4
// antithetic pairs of the noise draws: its thousand joint draws over every
// cell would otherwise cost more than the rest of the search.
constexpr int kIntervalNoisePairs = 4;
// The features surrogate fits up to four GPs: each one's hyperparameters on
// a strided 100 of the commands (the reward GP's 150), for the same time.
constexpr int kFeatureFitInputs = 100;

// Draws of one GP's latent function at the rows of `cells` (t x draws),
// v = L^-1 K(data, cells) and mean their posterior.
std::optional<Eigen::MatrixXd> joint_draws_of(const GaussianProcess& gp,
                                              const Eigen::MatrixXd& v,
                                              const Eigen::VectorXd& mean,
                                              const Eigen::MatrixXd& cells,
                                              int draws, uint64_t seed) {
  const Eigen::Index t = cells.rows();
  // The lower triangle only (what the Cholesky factor reads): half the
  // product's work.
  Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(t, t);
  cov.selfadjointView<Eigen::Lower>().rankUpdate(v.transpose(), -1.0);
  for (Eigen::Index j = 0; j < t; ++j)
    for (Eigen::Index i = j; i < t; ++i)
      cov(i, j) += gp.prior_covariance(cells.row(i).transpose(),
                                       cells.row(j).transpose());
  const double scale =
      gp.hyperparameters().signal_sd * gp.hyperparameters().signal_sd;
  Eigen::LLT<Eigen::MatrixXd> llt;
  // The posterior of nearby cells is nearly singular: a growing jitter.
  for (double jitter = 1e-10; jitter < 1; jitter *= 10) {
    llt.compute(cov + jitter * scale * Eigen::MatrixXd::Identity(t, t));
    if (llt.info() == Eigen::Success) break;
  }
  if (llt.info() != Eigen::Success) return std::nullopt;
  Rng rng(seed);
  Eigen::MatrixXd z(t, draws);
  for (Eigen::Index j = 0; j < z.cols(); ++j)
    for (Eigen::Index i = 0; i < z.rows(); ++i) z(i, j) = rng.normal();
  return Eigen::MatrixXd((llt.matrixL() * z).colwise() + mean);
}

// The cells that can be the best, for the interval's draws: every cell
// with the reward surrogate; with the features one, those whose largest of
// the 64 latent draws of their reward reaches the smallest of the believed
// best's (the others' chance to be a draw's best is far below what a
// thousand draws resolve, and leaving them out spares the joint draws of
// four GPs over every cell).
std::vector<Eigen::Index> interval_cells(const ColumnScores& c, Eigen::Index t,
                                         Eigen::Index best) {
  std::vector<Eigen::Index> cells;
  if (c.draws.empty()) {
    for (Eigen::Index j = 0; j < t; ++j) cells.push_back(j);
    return cells;
  }
  const auto& top = c.draws[static_cast<size_t>(best)].given_latent;
  const double floor = *std::min_element(top.begin(), top.end());
  for (Eigen::Index j = 0; j < t; ++j) {
    const auto& g = c.draws[static_cast<size_t>(j)].given_latent;
    if (j == best || *std::max_element(g.begin(), g.end()) >= floor)
      cells.push_back(j);
  }
  return cells;
}

// The reward at the cells `which` in each joint draw (|which| x draws): the
// reward GP's draws, or the expected reward of one push given the features'
// draws.
std::optional<Eigen::MatrixXd> reward_draws(
    const DirectionSearch& search,
    const std::vector<GaussianProcess::Posterior>& post,
    const Eigen::MatrixXd& all_cells, const std::vector<Eigen::Index>& which,
    const SearchSettings& s) {
  const auto n = static_cast<Eigen::Index>(which.size());
  Eigen::MatrixXd cells(n, all_cells.cols());
  for (Eigen::Index k = 0; k < n; ++k)
    cells.row(k) = all_cells.row(which[static_cast<size_t>(k)]);
  std::vector<std::optional<Eigen::MatrixXd>> drawn(search.gps.size());
  // The GPs are independent: their draws in parallel, each in its slot.
  tbb::parallel_for(size_t{0}, search.gps.size(), [&](size_t g) {
    // The first GP's stream is the seed's own (the reward surrogate's
    // draws as they were before the features surrogate).
    const uint64_t seed = g == 0 ? s.seed : run_seed(s.seed, g);
    Eigen::MatrixXd v(post[g].whitened.rows(), n);
    Eigen::VectorXd mean(n);
    for (Eigen::Index k = 0; k < n; ++k) {
      v.col(k) = post[g].whitened.col(which[static_cast<size_t>(k)]);
      mean[k] = post[g].mean[which[static_cast<size_t>(k)]];
    }
    drawn[g] =
        joint_draws_of(search.gps[g], v, mean, cells, s.best_draws, seed);
  });
  std::vector<Eigen::MatrixXd> per_gp;
  for (auto& d : drawn) {
    if (!d) return std::nullopt;
    per_gp.push_back(std::move(*d));
  }
  if (search.surrogate == SurrogateKind::kReward) return per_gp.front();
  const auto f = static_cast<Eigen::Index>(per_gp.size());
  Eigen::VectorXd noise_sd(f);
  for (Eigen::Index i = 0; i < f; ++i)
    noise_sd[i] = search.gps[static_cast<size_t>(i)].hyperparameters().noise_sd;
  const Eigen::MatrixXd noise =
      antithetic_subset(search.draws.noise, kIntervalNoisePairs);
  Eigen::MatrixXd r(cells.rows(), s.best_draws);
  tbb::parallel_for(Eigen::Index{0}, r.cols(), [&](Eigen::Index j) {
    Eigen::VectorXd latent(f);
    for (Eigen::Index c = 0; c < r.rows(); ++c) {
      for (Eigen::Index i = 0; i < f; ++i)
        latent[i] = per_gp[static_cast<size_t>(i)](c, j);
      r(c, j) = expected_push_reward(latent, noise_sd, noise,
                                     search.reward_of_features);
    }
  });
  return r;
}

// Where the maximum of each draw falls.
void add_best_interval(BelievedBest& best, const Eigen::MatrixXd& draws,
                       const std::vector<Eigen::Index>& cells,
                       const DirectionLattice& lattice) {
  std::array<std::vector<double>, 3> where;
  long same = 0;
  for (Eigen::Index j = 0; j < draws.cols(); ++j) {
    Eigen::Index arg = 0;
    draws.col(j).maxCoeff(&arg);
    const auto cell = static_cast<size_t>(cells[static_cast<size_t>(arg)]);
    same += cell == best.cell;
    const Eigen::Vector3d c = lattice.command(cell);
    for (int k = 0; k < 3; ++k) where[k].push_back(c[k]);
  }
  best.probability =
      static_cast<double>(same) / static_cast<double>(draws.cols());
  std::array<std::array<double, 2>, 3> interval{};
  for (int k = 0; k < 3; ++k)
    interval[k] = {percentile(where[k], 0.025), percentile(where[k], 0.975)};
  best.interval = interval;
}

// Column p of a GP's current posterior covariance over the evaluation set,
// less the believer's earlier updates, as the rank-one update of one more
// push there: s / sqrt(variance_p + sigma_n^2).
Eigen::VectorXd believer_update(const GaussianProcess& gp,
                                const GaussianProcess::Posterior& post,
                                const EvaluationSet& e,
                                const std::vector<Eigen::VectorXd>& updates,
                                double variance_p, Eigen::Index p) {
  Eigen::VectorXd column = -(post.whitened.transpose() * post.whitened.col(p));
  for (Eigen::Index j = 0; j < column.size(); ++j)
    column[j] += gp.prior_covariance(e.inputs.row(j).transpose(),
                                     e.inputs.row(p).transpose());
  for (const Eigen::VectorXd& u : updates) column -= u * u[p];
  const double noise_sd = gp.hyperparameters().noise_sd;
  return column / std::sqrt(variance_p + noise_sd * noise_sd);
}

// The kriging believer's batch: each pick is answered by its posterior
// mean, which leaves every GP's means as they are and lowers its variances
// by the rank-one update of one more push (noise sigma_n^2) there; the
// picked cell joins the incumbent's pushed inputs. Returns the first
// pick's scores.
ColumnScores pick_batch(DirectionSearch& search,
                        const std::vector<GaussianProcess::Posterior>& post,
                        const EvaluationSet& e, const DirectionLattice& lattice,
                        const SearchSettings& s) {
  const auto t = static_cast<Eigen::Index>(lattice.size());
  std::vector<Eigen::VectorXd> variance;
  for (const auto& p : post) variance.push_back(p.variance);
  std::vector<size_t> pushed = e.pushed;
  // Per GP, s_k / sqrt(d_k) over all columns.
  std::vector<std::vector<Eigen::VectorXd>> updates(search.gps.size());
  std::vector<bool> chosen(lattice.size(), false);
  ColumnScores first;
  for (int b = 0; b < s.batch && b < static_cast<int>(t); ++b) {
    const ColumnScores c = score_columns(search, post, variance);
    const double incumbent = incumbent_of(c.mean, c.sd, pushed, s.rule);
    if (b == 0) search.incumbent = incumbent, first = c;
    std::optional<size_t> pick;
    double best_value = -INFINITY;
    for (size_t cell = 0; cell < lattice.size(); ++cell) {
      const auto i = static_cast<Eigen::Index>(cell);
      const double a = acquisition(s, c, i, incumbent);
      if (b == 0)
        search.cells[cell] = {c.mean[i], c.sd[i], a, search.cells[cell].pushes};
      // Ties go to the first cell in the lattice's order.
      if (!chosen[cell] && a > best_value) best_value = a, pick = cell;
    }
    const auto p = static_cast<Eigen::Index>(*pick);
    chosen[*pick] = true;
    search.suggestions.push_back({*pick, c.mean[p], c.sd[p], best_value});
    if (b + 1 >= s.batch) break;
    for (size_t g = 0; g < search.gps.size(); ++g) {
      updates[g].push_back(believer_update(search.gps[g], post[g], e,
                                           updates[g], variance[g][p], p));
      variance[g] = (variance[g] - updates[g].back().cwiseAbs2()).cwiseMax(0.0);
    }
    pushed.push_back(*pick);
  }
  return first;
}

}  // namespace

const char* surrogate_key(SurrogateKind kind) {
  return kind == SurrogateKind::kFeatures ? "features" : "reward";
}

std::optional<SurrogateKind> surrogate_kind(const std::string& key) {
  for (SurrogateKind k : {SurrogateKind::kFeatures, SurrogateKind::kReward}) {
    if (key == surrogate_key(k)) return k;
  }
  return std::nullopt;
}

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
  std::vector<const PushRow*> kept;
  std::vector<Eigen::VectorXd> features;
  for (const PushRow& r : rows) {
    auto f = push_features(r, settings, kind);
    if (!f) continue;
    kept.push_back(&r);
    features.push_back(std::move(*f));
  }
  if (left_out) *left_out = static_cast<long>(rows.size() - kept.size());
  SearchObservations o;
  o.feature_names = reward_features(kind);
  o.reward_of_features = reward_of_features(kind, settings);
  const auto n = static_cast<Eigen::Index>(kept.size());
  o.commands.resize(n, 3);
  o.rewards.resize(n);
  o.features.resize(n, static_cast<Eigen::Index>(o.feature_names.size()));
  for (Eigen::Index i = 0; i < n; ++i) {
    const PushRow& r = *kept[static_cast<size_t>(i)];
    o.commands.row(i) << r.theta_deg, r.alpha_deg, r.distance_mm;
    o.features.row(i) = features[static_cast<size_t>(i)].transpose();
    // The same code and value as reward-map's.
    o.rewards[i] = *reward_value(push_rewards(r, settings), kind);
  }
  return o;
}

RewardSurface predict_reward(const DirectionSearch& search,
                             const Eigen::MatrixXd& inputs) {
  std::vector<GaussianProcess::Posterior> post(search.gps.size());
  std::vector<Eigen::VectorXd> variance(search.gps.size());
  tbb::parallel_for(size_t{0}, search.gps.size(), [&](size_t g) {
    GaussianProcess::Predictions p = search.gps[g].predict_all(inputs);
    post[g].mean = std::move(p.mean);
    variance[g] = std::move(p.variance);
  });
  ColumnScores c = score_columns(search, post, variance);
  return {std::move(c.mean), std::move(c.sd)};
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
  const bool features = s.surrogate == SurrogateKind::kFeatures;
  GpFitOptions options =
      fit_options(obs, lattice, use_distance, s.fit_evaluations);
  if (features) options.max_fit_inputs = kFeatureFitInputs;
  DirectionSearch search;
  search.surrogate = s.surrogate;
  search.uses_distance = use_distance;
  search.modelled =
      features ? obs.feature_names : std::vector<std::string>{"reward"};
  // One fit per modelled quantity, in parallel, each in its slot.
  std::vector<std::optional<GaussianProcess>> fitted(search.modelled.size());
  tbb::parallel_for(size_t{0}, fitted.size(), [&](size_t g) {
    GpFitOptions o = options;
    if (g < warm.size()) o.warm_starts.push_back(warm[g]);
    const Eigen::VectorXd y =
        features
            ? Eigen::VectorXd(obs.features.col(static_cast<Eigen::Index>(g)))
            : obs.rewards;
    fitted[g] = fit_gaussian_process(aggregate_observations(inputs, y), o);
  });
  for (auto& gp : fitted) search.gps.push_back(std::move(*gp));
  if (features) {
    search.reward_of_features = obs.reward_of_features;
    search.draws = common_draws(static_cast<int>(search.gps.size()),
                                s.latent_draws, s.noise_draws, s.seed);
  }
  search.cells.resize(lattice.size());
  for (Eigen::Index i = 0; i < obs.commands.rows(); ++i) {
    const auto c = lattice.find(obs.commands(i, 0), obs.commands(i, 1),
                                obs.commands(i, 2));
    if (c) ++search.cells[*c].pushes;
  }
  const EvaluationSet e =
      evaluation_set(search.gps.front(), lattice, use_distance);
  std::vector<GaussianProcess::Posterior> post(search.gps.size());
  tbb::parallel_for(size_t{0}, post.size(), [&](size_t g) {
    post[g] = search.gps[g].posterior_at(e.inputs);
  });
  const auto t = static_cast<Eigen::Index>(lattice.size());
  const ColumnScores first = pick_batch(search, post, e, lattice, s);
  Eigen::Index best = 0;
  first.mean.head(t).maxCoeff(&best);
  search.best.cell = static_cast<size_t>(best);
  search.best.mean = search.cells[search.best.cell].mean;
  search.best.sd = search.cells[search.best.cell].sd;
  if (s.best_draws > 0) {
    const std::vector<Eigen::Index> cells = interval_cells(first, t, best);
    const auto draws =
        reward_draws(search, post, e.inputs.topRows(t), cells, s);
    if (draws) add_best_interval(search.best, *draws, cells, lattice);
  }
  return search;
}

}  // namespace pushlab
