#include "pushlab/rewards/feature_reward.h"

#include "pushlab/rewards/push_rewards.h"

namespace pushlab {

std::vector<std::string> reward_features(RewardKind kind) {
  switch (kind) {
    case RewardKind::kHaptic:
      return {"pk1", "pk2", "pk4"};
    case RewardKind::kVisual:
      return {"r_v"};
    default:
      return {"r_v", "pk1", "pk2", "pk4"};
  }
}

std::optional<Eigen::VectorXd> push_features(const PushRow& p,
                                             const RewardSettings& s,
                                             RewardKind kind) {
  const bool visual = kind != RewardKind::kHaptic;
  const bool haptic = kind != RewardKind::kVisual;
  if (visual && !p.vr) return std::nullopt;
  if (haptic && !(p.pk1 && p.pk2 && p.pk4)) return std::nullopt;
  Eigen::VectorXd f(static_cast<Eigen::Index>(reward_features(kind).size()));
  Eigen::Index i = 0;
  if (visual) f[i++] = visual_reward(*p.vr, s);
  if (haptic) f.tail<3>() << *p.pk1, *p.pk2, *p.pk4;
  return f;
}

FeatureReward reward_of_features(RewardKind kind, const RewardSettings& s) {
  switch (kind) {
    case RewardKind::kHaptic:
      return [s](const double* f) {
        return haptic_reward({f[0], f[1], f[2]}, s);
      };
    case RewardKind::kVisual:
      return [](const double* f) { return f[0]; };
    default:
      return [s](const double* f) {
        return s.w_h * haptic_reward({f[1], f[2], f[3]}, s) + s.w_v * f[0];
      };
  }
}

}  // namespace pushlab
