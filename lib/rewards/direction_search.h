#pragma once

// The search for the best push direction (thesis section 6.3, "Haptic
// efficient"; docs/methods.md section 10): a Gaussian process of the reward
// over the push commands done so far, the next push(es) by an acquisition
// rule and the believed best direction with its interval.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "pushlab/io/push_table_reader.h"
#include "pushlab/rewards/direction_lattice.h"
#include "pushlab/rewards/reward_map.h"
#include "pushlab/stats/gaussian_process.h"
#include "pushlab/stats/reward_draws.h"

namespace pushlab {

enum class AcquisitionRule {
  kExpectedImprovement,           // EI over the best posterior mean pushed
  kAugmentedExpectedImprovement,  // AEI: EI for noisy pushes (the default)
  kUpperConfidenceBound
};

// What the GPs model (docs/methods.md 10): the features the reward is
// computed from, one GP each, the reward by Monte Carlo over their
// posterior (the default); or the reward of each push itself.
enum class SurrogateKind { kFeatures, kReward };
// "features", "reward".
const char* surrogate_key(SurrogateKind kind);
std::optional<SurrogateKind> surrogate_kind(const std::string& key);

// "aei", "ei", "ucb" (suggest.json, provenance).
const char* acquisition_key(AcquisitionRule rule);
// The rule of a key; none for another text.
std::optional<AcquisitionRule> acquisition_rule(const std::string& key);

struct SearchSettings {
  SurrogateKind surrogate = SurrogateKind::kFeatures;
  // The features surrogate's common random numbers: draws of the latent
  // features and of one push's noise (their seed is `seed`).
  int latent_draws = 64;
  int noise_draws = 32;
  AcquisitionRule rule = AcquisitionRule::kAugmentedExpectedImprovement;
  double xi = 0;     // EI's margin over the incumbent (reward units)
  double kappa = 2;  // UCB's sd multiplier
  int batch = 1;     // suggestions, after the first by the kriging believer
  // Posterior draws for the believed best's interval (0: none).
  int best_draws = 1000;
  uint64_t seed = 1;
  int fit_evaluations = 150;  // Nelder-Mead budget per start
  // Whether P_l is an input of the GP: when the pushes or the lattice vary
  // it. Unset: decided from them.
  std::optional<bool> use_distance;
};

// The rewards of the pushes done so far: one row (theta_deg, alpha_deg,
// P_l mm) per push, with the features the reward was computed from (for
// the features surrogate; may be empty for the reward one).
struct SearchObservations {
  Eigen::MatrixXd commands;  // n x 3
  Eigen::VectorXd rewards;
  Eigen::MatrixXd features;  // n x features
  std::vector<std::string> feature_names;
  FeatureReward reward_of_features;  // rewards[i] of features.row(i)
};

// The pushes of `rows` with reward `kind` (reward-map's, docs/methods.md
// 2) and its features (feature_reward.h); `left_out` counts those
// without it.
SearchObservations reward_observations(const std::vector<PushRow>& rows,
                                       const RewardSettings& settings,
                                       RewardKind kind, long* left_out);

struct CellEstimate {
  // Posterior of the reward: of the latent reward (reward surrogate), of
  // the expected reward of one push (features surrogate).
  double mean = 0, sd = 0;
  double acquisition = 0;  // of the first suggestion's choice
  long pushes = 0;         // pushes done at the cell
};

struct DirectionSuggestion {
  size_t cell = 0;
  double mean = 0, sd = 0, acquisition = 0;  // when it was chosen
};

struct BelievedBest {
  size_t cell = 0;          // the largest posterior mean
  double mean = 0, sd = 0;  // the reward there
  // Over the posterior draws: the fraction whose best cell is `cell`, and
  // the 2.5 and 97.5 percentiles of their best cell's theta, alpha, P_l.
  std::optional<double> probability;
  std::optional<std::array<std::array<double, 2>, 3>> interval;
};

struct DirectionSearch {
  SurrogateKind surrogate = SurrogateKind::kReward;
  // What each GP models: "reward", or the features' names.
  std::vector<std::string> modelled;
  std::vector<GaussianProcess> gps;
  FeatureReward reward_of_features;  // features surrogate
  CommonDraws draws;                 // features surrogate
  bool uses_distance = false;
  // EI's: the largest posterior mean over the inputs pushed; AEI's: the
  // posterior mean at the input pushed with the largest mean - sd.
  double incumbent = 0;
  std::vector<CellEstimate> cells;  // by lattice cell
  std::vector<DirectionSuggestion> suggestions;
  BelievedBest best;
};

// The GP's inputs of a command: (theta, alpha) or (theta, alpha, P_l).
Eigen::VectorXd search_input(const Eigen::Vector3d& command, bool use_distance);

// The surrogate's reward mean and sd at each row of `inputs` (the GPs'
// inputs), as `cells` has them at the lattice.
struct RewardSurface {
  Eigen::VectorXd mean, sd;
};
RewardSurface predict_reward(const DirectionSearch& search,
                             const Eigen::MatrixXd& inputs);

// Fits the GPs (warm_starts: e.g. the previous search's hyperparameters,
// one per modelled quantity) and picks `settings.batch` cells. Needs at
// least one observation.
DirectionSearch search_directions(
    const SearchObservations& observations, const DirectionLattice& lattice,
    const SearchSettings& settings,
    const std::vector<GpHyperparameters>& warm_starts = {});

}  // namespace pushlab
