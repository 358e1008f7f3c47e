#pragma once

// The features a reward of docs/methods.md section 2 is computed from, for
// the features surrogate of the direction search (section 10): R_V for the
// visual part (V_r . V_r' is linear in V_r, so its projection is the one
// visual feature that matters), pk1, pk2, pk4 for R_H.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "pushlab/io/push_table_reader.h"
#include "pushlab/rewards/reward_map.h"
#include "pushlab/rewards/reward_settings.h"
#include "pushlab/stats/reward_draws.h"

namespace pushlab {

// "r_v", "pk1", "pk2", "pk4" as `kind` needs them, in that order: combined
// all four, haptic the last three, visual r_v.
std::vector<std::string> reward_features(RewardKind kind);

// One push's features in reward_features(kind)'s order; none when one is
// missing (exactly when the reward is).
std::optional<Eigen::VectorXd> push_features(const PushRow& push,
                                             const RewardSettings& settings,
                                             RewardKind kind);

// The reward `kind` of features in reward_features(kind)'s order: the same
// value push_rewards gives for the push they came from.
FeatureReward reward_of_features(RewardKind kind,
                                 const RewardSettings& settings);

}  // namespace pushlab
