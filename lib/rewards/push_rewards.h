#pragma once

#include <optional>

#include "pushlab/io/push_table_reader.h"
#include "pushlab/rewards/reward_settings.h"

namespace pushlab {

// Eq. 4.2: R_H = -sqrt(sum_i ((pK_i - pK'_i) / w_i)^2), pK = [pk1, pk2, pk4].
double haptic_reward(const Vec3& pk, const RewardSettings& settings);
// Eq. 4.3: R_V = V_r . V_r' (rad).
double visual_reward(const Vec3& vr, const RewardSettings& settings);

// The three rewards of one push; each is missing when a feature it needs is
// (R_total needs both).
struct PushRewards {
  std::optional<double> r_h, r_v, r_total;
};
PushRewards push_rewards(const PushRow& push, const RewardSettings& settings);

}  // namespace pushlab
