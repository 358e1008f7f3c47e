#pragma once

#include <array>
#include <optional>
#include <string>

namespace pushlab {

using Vec3 = std::array<double, 3>;

// Everything the rewards of docs/methods.md section 2 depend on.
struct RewardSettings {
  Vec3 pk_ref{};      // pK' = [pk1', pk2', pk4'] (the thesis's "pk3" is pk4)
  Vec3 pk_weights{};  // w_Euc, all > 0
  Vec3 axis{};        // expected rotation axis V_r', unit length
  double w_h = 1;     // R_total = w_h R_H + w_v R_V
  double w_v = 1;
  std::string manipulation;  // "yaw", "pitch" or "" (everything given)
};

// The thesis settings (section 4.5) for "yaw" or "pitch".
RewardSettings thesis_reward_settings(const std::string& manipulation);

// What the command line gave; anything not given comes from the thesis
// settings of `manipulation`.
struct RewardOverrides {
  std::string manipulation;
  std::optional<Vec3> pk_ref, pk_weights, axis;
  std::optional<double> w_h, w_v;
};

// Throws SettingError naming the fields when a setting is neither given nor
// implied by `manipulation`, a weight is not > 0, or the axis is zero. A
// given axis is normalised (V_r' is a unit vector in Eq. 4.3).
RewardSettings resolve_reward_settings(const RewardOverrides& given);

}  // namespace pushlab
