#pragma once

#include <cstdint>

#include "pushlab/rewards/reward_map.h"

namespace pushlab {

// The default resamples and the fixed default seed: the same intervals on
// every run.
constexpr long kSubgridResamples = 1000;
constexpr std::uint64_t kSubgridSeed = 1;

// Sets optimum[kind].subgrid.spread of every reward (docs/methods.md
// section 2): in each of `resamples` resamples the pushes of every cell that
// have the reward are drawn with replacement (as many as there are, n), the
// cell means recomputed (their deviation from the cell's mean widened by
// sqrt(n / (n - 1)), so that their variance is the mean's), and the best
// cell and its 3x3 sub-grid fit redone;
// the optimum's sd and 95 % interval are over the resamples. A cell holding
// a single push would stay fixed, so where the best cell's 3x3
// neighbourhood has one there is no interval (SubgridSpread::reason), nor
// without a sub-grid fit; such cells elsewhere stay fixed.
// std::mt19937_64 from `seed`, the same for every reward.
void add_subgrid_bootstrap(RewardMap& map, long resamples, std::uint64_t seed);

}  // namespace pushlab
