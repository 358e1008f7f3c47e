#pragma once

// Exploration campaigns on the RBFN simulator (thesis sections 6.2, 6.3;
// docs/methods.md section 10): how many pushes each strategy needs before
// its believed best direction is within one cell of the true best and stays
// there.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "pushlab/learn/simulator.h"
#include "pushlab/rewards/direction_lattice.h"
#include "pushlab/rewards/direction_search.h"
#include "pushlab/rewards/reward_settings.h"

namespace pushlab {

enum class ExploreStrategy {
  kGrid = 0,           // every cell in the thesis's order
  kRandom = 1,         // every cell in a random order
  kSuggest = 2,        // the GP search on R_total
  kSuggestHaptic = 3,  // the GP search on R_H alone
};
constexpr std::array<ExploreStrategy, 4> kExploreStrategies{
    ExploreStrategy::kGrid, ExploreStrategy::kRandom, ExploreStrategy::kSuggest,
    ExploreStrategy::kSuggestHaptic};
// "grid", "random", "suggest", "suggest-haptic".
const char* strategy_key(ExploreStrategy strategy);
// For figures: "grid (thesis order)", ...
const char* strategy_title(ExploreStrategy strategy);

struct ExploreSettings {
  DirectionLattice lattice;
  RewardSettings rewards;  // of R_total, the target of every strategy
  int budget = 0;          // pushes per campaign; 0: one per cell
  // Cells of the space-filling start of the GP searches (maximin from a
  // random cell).
  int initial = 5;
  int runs = 50;
  uint64_t seed = 1;
  // A push's features are the simulator's plus N(0, (noise x residual_sd)^2)
  // per network (R_V, pk1, pk2, pk4).
  double noise = 1;
  std::array<double, 4> residual_sd{};
  SearchSettings search;  // acquisition; its best_draws are not used
};

// The push noise of each network at the lattice's distances, from pushes
// of the simulator's training experiment commanded at one of those P_l:
// where commands repeat (several density sessions), the pooled sd of a
// network's target over the repeats of each command (push-to-push noise
// alone); else the rms of its residuals (target - network), which also
// holds what the network does not follow. Throws InputError naming the
// first table when a network has no such push.
struct PushNoise {
  std::array<double, 4> sd{};
  std::array<bool, 4> from_repeats{};
};
PushNoise push_noise_at(const Simulator& simulator,
                        const std::vector<PushTable>& tables,
                        const std::vector<double>& distances);

// The true reward of every cell: the expected reward of one push there,
// the mean over the push noise (what reward-map's cell means tend to with
// ever more repeats; docs/methods.md 10), and where R_total and R_H are
// best by it. The rewards of the noise-free features beside them.
struct ExploreTruth {
  std::vector<double> combined, haptic;
  std::vector<double> combined_noise_free, haptic_noise_free;
  size_t best = 0, haptic_best = 0;
};
ExploreTruth simulated_truth(const Simulator& simulator,
                             const ExploreSettings& settings);

// One campaign: after push n (index n - 1) the believed best cell and its
// regret (true R_total of the best minus that of the believed best).
struct Campaign {
  std::vector<size_t> pushed, believed;
  std::vector<double> regret;
  // The pushes after which the believed best is within one cell of the true
  // best and stays there to the end of the budget; none if it is not at
  // the end.
  std::optional<int> found_at;
};

// Run `run` of a strategy: the design and the push noise come from
// (seed, run) alone, the same for every strategy (paired runs).
Campaign run_campaign(const Simulator& simulator,
                      const ExploreSettings& settings,
                      const ExploreTruth& truth, ExploreStrategy strategy,
                      int run);

// The first n of `found` (pushes, or none for a campaign that did not
// find): the median with its distribution-free 95 % interval (order
// statistics of the binomial(n, 1/2)); a campaign that did not find counts
// as more than every budget, so a median or bound that falls on one is none.
struct FoundSummary {
  int runs = 0, found = 0;
  std::optional<double> median, ci_low, ci_high;
};
FoundSummary summarise_found(const std::vector<std::optional<int>>& found);

}  // namespace pushlab
