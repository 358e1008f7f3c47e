#include "pushlab/learn/exploration.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>

#include "pushlab/io/input_error.h"
#include "pushlab/rewards/feature_reward.h"
#include "pushlab/rewards/push_rewards.h"
#include "pushlab/stats/rng.h"
#include "pushlab/stats/summary.h"

namespace pushlab {
namespace {

// The design's and the noise's streams of a run: distinct, and the same for
// every strategy.
constexpr uint64_t kNoiseStream = 0x6e6f697365ULL;
constexpr uint64_t kTruthStream = 0x7472757468ULL;
// Noise draws of the expected reward of each cell.
constexpr int kTruthDraws = 4000;

struct PushRewardPair {
  double combined = 0, haptic = 0;
};

// A push's features in reward_features' order (R_V, pk1, pk2, pk4).
Eigen::Vector4d features_of(const SimulatorOutputs& o) {
  return {o.r_v, o.pk1, o.pk2, o.pk4};
}

// reward-map's rewards (docs/methods.md 2) of simulated features: V_r is
// put along V_r' with length R_V, so that R_V = V_r . V_r' is the visual
// network's output.
PushRewardPair rewards_of(const SimulatorOutputs& o, const RewardSettings& s) {
  PushRow row;
  row.pk1 = o.pk1;
  row.pk2 = o.pk2;
  row.pk4 = o.pk4;
  row.vr = {o.r_v * s.axis[0], o.r_v * s.axis[1], o.r_v * s.axis[2]};
  const PushRewards r = push_rewards(row, s);
  return {*r.r_total, *r.r_h};
}

// The features of one push: the networks' outputs plus noise x residual sd
// x z per network.
SimulatorOutputs noisy(SimulatorOutputs o, const ExploreSettings& s,
                       const std::array<double, 4>& z) {
  o.r_v += s.noise * s.residual_sd[0] * z[0];
  o.pk1 += s.noise * s.residual_sd[1] * z[1];
  o.pk2 += s.noise * s.residual_sd[2] * z[2];
  o.pk4 += s.noise * s.residual_sd[3] * z[3];
  return o;
}

size_t argmax(const std::vector<double>& v) {
  return static_cast<size_t>(std::max_element(v.begin(), v.end()) - v.begin());
}

// Squared distance of two cells in lattice steps.
long cell_distance2(const DirectionLattice& lattice, size_t a, size_t b) {
  const auto pa = lattice.position(a), pb = lattice.position(b);
  long d = 0;
  for (int k = 0; k < 3; ++k) {
    const long e = static_cast<long>(pa[k]) - static_cast<long>(pb[k]);
    d += e * e;
  }
  return d;
}

// A space-filling start: a random cell, then each time the cell farthest
// (in lattice steps) from those chosen, ties broken at random.
std::vector<size_t> maximin_design(const DirectionLattice& lattice, size_t n,
                                   Rng& rng) {
  std::vector<size_t> chosen{static_cast<size_t>(rng.below(lattice.size()))};
  while (chosen.size() < std::min(n, lattice.size())) {
    std::vector<size_t> farthest;
    long best = -1;
    for (size_t c = 0; c < lattice.size(); ++c) {
      long nearest = std::numeric_limits<long>::max();
      for (size_t p : chosen)
        nearest = std::min(nearest, cell_distance2(lattice, c, p));
      if (nearest > best) best = nearest, farthest.clear();
      if (nearest == best) farthest.push_back(c);
    }
    chosen.push_back(farthest[rng.below(farthest.size())]);
  }
  return chosen;
}

// The order a campaign pushes the cells in (grid, random) or its first
// `initial` distinct cells (the GP searches).
std::vector<size_t> design(const ExploreSettings& s, ExploreStrategy strategy,
                           Rng& rng) {
  std::vector<size_t> order(s.lattice.size());
  std::iota(order.begin(), order.end(), 0);
  if (strategy == ExploreStrategy::kGrid) return order;
  if (strategy == ExploreStrategy::kRandom) {
    // Fisher-Yates with the run's own generator.
    for (size_t i = order.size(); i > 1; --i)
      std::swap(order[i - 1], order[rng.below(i)]);
    return order;
  }
  return maximin_design(s.lattice, static_cast<size_t>(s.initial), rng);
}

// Grid and random: the thesis's reading, the cell with the best mean of
// the pushes done there (ties: the first in the lattice's order).
size_t best_observed(const std::vector<double>& sum,
                     const std::vector<long>& count) {
  size_t best = 0;
  double value = -INFINITY;
  for (size_t c = 0; c < sum.size(); ++c) {
    if (count[c] == 0) continue;
    const double mean = sum[c] / static_cast<double>(count[c]);
    if (mean > value) value = mean, best = c;
  }
  return best;
}

}  // namespace

const char* strategy_key(ExploreStrategy strategy) {
  static const char* keys[] = {"grid", "random", "suggest", "suggest-haptic"};
  return keys[static_cast<int>(strategy)];
}

const char* strategy_title(ExploreStrategy strategy) {
  static const char* titles[] = {"grid (thesis order)", "random order",
                                 "suggest (R_total)",
                                 "suggest-haptic (R_H alone)"};
  return titles[static_cast<int>(strategy)];
}

PushNoise push_noise_at(const Simulator& simulator,
                        const std::vector<PushTable>& tables,
                        const std::vector<double>& distances) {
  PushNoise noise;
  for (int net = 0; net < kSimulatorNetworks; ++net) {
    std::map<std::array<double, 3>, std::vector<double>> by_command;
    double residual_ss = 0;
    long n = 0;
    for (const PushTable& table : tables) {
      for (const PushRow& p : table.rows) {
        const bool at = std::any_of(
            distances.begin(), distances.end(),
            [&](double d) { return std::fabs(d - p.distance_mm) < 1e-9; });
        const auto y = network_target(p, net, simulator.rewards);
        if (!at || !y) continue;
        by_command[{p.theta_deg, p.alpha_deg, p.distance_mm}].push_back(*y);
        const double r =
            *y - simulator.evaluate(
                     net, simulator.standardise(p.theta_deg, p.alpha_deg,
                                                p.distance_mm));
        residual_ss += r * r;
        ++n;
      }
    }
    if (n == 0) {
      throw_in_file(tables.front().file,
                    fmt::format("no push with {} at the explored P_l: the "
                                "push noise needs the simulator's training "
                                "pushes there",
                                network_name(net)));
    }
    double within_ss = 0;
    long dof = 0;
    for (const auto& [command, values] : by_command) {
      if (values.size() < 2) continue;
      const Summary s = summarize(values);
      within_ss += *s.sd * *s.sd * static_cast<double>(values.size() - 1);
      dof += static_cast<long>(values.size()) - 1;
    }
    const auto k = static_cast<size_t>(net);
    noise.from_repeats[k] = dof > 0;
    noise.sd[k] = dof > 0 ? std::sqrt(within_ss / static_cast<double>(dof))
                          : std::sqrt(residual_ss / static_cast<double>(n));
  }
  return noise;
}

ExploreTruth simulated_truth(const Simulator& simulator,
                             const ExploreSettings& settings) {
  // The same noise draws for every cell: differences between cells carry
  // no Monte Carlo noise of their own draws.
  const int draws = settings.noise > 0 ? kTruthDraws : 1;
  std::vector<std::array<double, 4>> noise(static_cast<size_t>(draws));
  Rng rng(run_seed(settings.seed, kTruthStream));
  for (auto& z : noise) {
    for (double& v : z) v = settings.noise > 0 ? rng.normal() : 0.0;
  }
  ExploreTruth t;
  for (size_t c = 0; c < settings.lattice.size(); ++c) {
    const Eigen::Vector3d x = settings.lattice.command(c);
    const SimulatorOutputs o = simulator.evaluate(x[0], x[1], x[2]);
    const PushRewardPair exact = rewards_of(o, settings.rewards);
    t.combined_noise_free.push_back(exact.combined);
    t.haptic_noise_free.push_back(exact.haptic);
    double combined = 0, haptic = 0;
    for (const auto& z : noise) {
      const PushRewardPair r =
          rewards_of(noisy(o, settings, z), settings.rewards);
      combined += r.combined;
      haptic += r.haptic;
    }
    t.combined.push_back(combined / draws);
    t.haptic.push_back(haptic / draws);
  }
  t.best = argmax(t.combined);
  t.haptic_best = argmax(t.haptic);
  return t;
}

Campaign run_campaign(const Simulator& simulator, const ExploreSettings& s,
                      const ExploreTruth& truth, ExploreStrategy strategy,
                      int run) {
  const auto run_index = static_cast<uint64_t>(run);
  Rng design_rng(run_seed(s.seed, run_index));
  Rng noise_rng(run_seed(s.seed ^ kNoiseStream, run_index));
  const int budget =
      s.budget > 0 ? s.budget : static_cast<int>(s.lattice.size());
  const std::vector<size_t> planned = design(s, strategy, design_rng);
  const bool gp = strategy == ExploreStrategy::kSuggest ||
                  strategy == ExploreStrategy::kSuggestHaptic;
  std::vector<double> sum(s.lattice.size(), 0);
  std::vector<long> count(s.lattice.size(), 0);
  const RewardKind kind = strategy == ExploreStrategy::kSuggestHaptic
                              ? RewardKind::kHaptic
                              : RewardKind::kCombined;
  SearchObservations obs;
  obs.commands.resize(budget, 3);
  obs.rewards.resize(budget);
  obs.feature_names = reward_features(kind);
  obs.reward_of_features = reward_of_features(kind, s.rewards);
  obs.features.resize(budget,
                      static_cast<Eigen::Index>(obs.feature_names.size()));
  SearchSettings search = s.search;
  search.best_draws = 0;
  std::vector<GpHyperparameters> warm;
  std::optional<size_t> next;
  Campaign c;
  for (int n = 0; n < budget; ++n) {
    const size_t cell =
        n < static_cast<int>(planned.size())
            ? planned[static_cast<size_t>(n)]
            : next.value_or(planned[static_cast<size_t>(n) % planned.size()]);
    const Eigen::Vector3d x = s.lattice.command(cell);
    std::array<double, 4> z{};
    for (double& v : z) v = noise_rng.normal();
    const SimulatorOutputs pushed =
        noisy(simulator.evaluate(x[0], x[1], x[2]), s, z);
    const PushRewardPair r = rewards_of(pushed, s.rewards);
    const Eigen::Vector4d f = features_of(pushed);
    const double reward =
        strategy == ExploreStrategy::kSuggestHaptic ? r.haptic : r.combined;
    c.pushed.push_back(cell);
    sum[cell] += reward;
    ++count[cell];
    obs.commands.row(n) = x.transpose();
    obs.rewards[n] = reward;
    obs.features.row(n) = kind == RewardKind::kHaptic
                              ? Eigen::VectorXd(f.tail<3>()).transpose()
                              : Eigen::VectorXd(f).transpose();
    size_t believed = best_observed(sum, count);
    if (gp) {
      SearchObservations done{obs.commands.topRows(n + 1),
                              obs.rewards.head(n + 1),
                              obs.features.topRows(n + 1), obs.feature_names,
                              obs.reward_of_features};
      const DirectionSearch d =
          search_directions(done, s.lattice, search, warm);
      warm.clear();
      for (const GaussianProcess& g : d.gps)
        warm.push_back(g.hyperparameters());
      believed = d.best.cell;
      next = d.suggestions.front().cell;
    }
    c.believed.push_back(believed);
    c.regret.push_back(truth.combined[truth.best] - truth.combined[believed]);
  }
  for (int n = budget; n >= 1; --n) {
    if (s.lattice.cell_distance(c.believed[static_cast<size_t>(n - 1)],
                                truth.best) > 1)
      break;
    c.found_at = n;
  }
  return c;
}

FoundSummary summarise_found(const std::vector<std::optional<int>>& found) {
  FoundSummary s;
  s.runs = static_cast<int>(found.size());
  std::vector<double> sorted;
  for (const auto& f : found) {
    s.found += f.has_value();
    sorted.push_back(f ? static_cast<double>(*f) : INFINITY);
  }
  if (sorted.empty()) return s;
  std::sort(sorted.begin(), sorted.end());
  auto finite = [](double v) {
    return std::isfinite(v) ? std::optional<double>(v) : std::nullopt;
  };
  const size_t n = sorted.size();
  const double mid =
      n % 2 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
  s.median = finite(mid);
  // The largest l with P(B <= l - 1) <= 0.025, B ~ binomial(n, 1/2): then
  // [x_(l), x_(n + 1 - l)] holds the median with probability >= 95 %.
  double cdf = 0;
  long l = 0;
  for (long k = 0; k < static_cast<long>(n); ++k) {
    const double pmf = std::exp(std::lgamma(n + 1.0) - std::lgamma(k + 1.0) -
                                std::lgamma(static_cast<double>(n - k) + 1) -
                                static_cast<double>(n) * std::log(2.0));
    if (cdf + pmf > 0.025) break;
    cdf += pmf;
    l = k + 1;
  }
  if (l >= 1) {
    s.ci_low = finite(sorted[static_cast<size_t>(l - 1)]);
    s.ci_high = finite(sorted[n - static_cast<size_t>(l)]);
  }
  return s;
}

}  // namespace pushlab
