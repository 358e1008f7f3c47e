#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "pushlab/io/push_table_reader.h"
#include "pushlab/rewards/grid_maxima.h"
#include "pushlab/rewards/push_rewards.h"
#include "pushlab/rewards/reward_settings.h"
#include "pushlab/rewards/subgrid_fit.h"
#include "pushlab/stats/summary.h"

namespace pushlab {

enum class RewardKind { kHaptic = 0, kVisual = 1, kCombined = 2 };
constexpr std::array<RewardKind, 3> kRewardKinds{
    RewardKind::kHaptic, RewardKind::kVisual, RewardKind::kCombined};
inline int index_of(RewardKind kind) { return static_cast<int>(kind); }

// Every spelling of a reward kind, in one place so that outputs, figures and
// messages cannot drift apart.
struct RewardNames {
  const char* key;        // "haptic": best.json keys, stdout (docs/cli.md)
  const char* symbol;     // "R_H": messages and labels
  const char* title;      // "haptic reward R_H": figure titles
  const char* file_stem;  // "haptic_reward": the heat map haptic_reward.png
  const char* needs;      // "V_r": what a push needs for it (figures)
};
const RewardNames& reward_names(RewardKind kind);
// reward_names(kind).key.
const char* reward_key(RewardKind kind);

// One push direction (theta, alpha) of the grid: the pushes commanded there
// and, per reward, mean / sd / n over those of them that have it.
struct RewardCell {
  double theta_deg = 0, alpha_deg = 0;
  long n = 0;
  std::array<Summary, 3> reward;  // by index_of(RewardKind)
};

// Where a reward is best: the global maximum cell, its sub-grid estimate and
// every local maximum (8-neighbourhood) of the cell means.
struct RewardOptimum {
  std::optional<GridPoint> grid;  // none when no cell has this reward
  SubgridOptimum subgrid;
  std::vector<GridPoint> local_maxima;
};

// The reward map of one push distance (docs/methods.md section 2).
struct RewardMap {
  double distance_mm = 0;
  RewardSettings settings;
  std::vector<PushRow> pushes;         // the pushes at this distance
  std::vector<PushRewards> rewards;    // parallel to pushes
  std::vector<double> thetas, alphas;  // distinct commanded values, sorted
  std::vector<RewardCell> cells;       // only where pushes exist; theta,
                                       // then alpha ascending
  std::array<long, 3> used{};          // pushes with the reward
  std::array<RewardOptimum, 3> optimum;

  long left_out(RewardKind kind) const {
    return static_cast<long>(pushes.size()) - used[index_of(kind)];
  }
  // Cell means on the theta x alpha lattice, NaN where none.
  GridValues values(RewardKind kind) const;
  // The grid itself: the pushes commanded at each lattice position, NaN
  // where none (the positions that are cells).
  GridValues commanded() const;
  // Position of a commanded direction in GridValues::z (i * alphas + j).
  size_t lattice_index(double theta_deg, double alpha_deg) const;
};

// A push's value of one reward.
std::optional<double> reward_value(const PushRewards& rewards, RewardKind kind);

RewardMap compute_reward_map(std::vector<PushRow> pushes,
                             const RewardSettings& settings,
                             double distance_mm);

// The distinct push distances of a table, ascending.
std::vector<double> push_distances(const std::vector<PushRow>& rows);
// The rows commanded at `distance_mm`.
std::vector<PushRow> pushes_at(const std::vector<PushRow>& rows,
                               double distance_mm);

}  // namespace pushlab
