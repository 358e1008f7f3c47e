#include "pushlab/rewards/push_rewards.h"

#include <cmath>

namespace pushlab {

double haptic_reward(const Vec3& pk, const RewardSettings& s) {
  double sum = 0;
  for (int i = 0; i < 3; ++i) {
    const double d = (pk[i] - s.pk_ref[i]) / s.pk_weights[i];
    sum += d * d;
  }
  return -std::sqrt(sum);
}

double visual_reward(const Vec3& vr, const RewardSettings& s) {
  return vr[0] * s.axis[0] + vr[1] * s.axis[1] + vr[2] * s.axis[2];
}

PushRewards push_rewards(const PushRow& p, const RewardSettings& s) {
  PushRewards r;
  if (p.pk1 && p.pk2 && p.pk4)
    r.r_h = haptic_reward({*p.pk1, *p.pk2, *p.pk4}, s);
  if (p.vr) r.r_v = visual_reward(*p.vr, s);
  if (r.r_h && r.r_v) r.r_total = s.w_h * *r.r_h + s.w_v * *r.r_v;
  return r;
}

}  // namespace pushlab
