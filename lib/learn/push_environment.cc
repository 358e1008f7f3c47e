#include "pushlab/learn/push_environment.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "pushlab/rewards/push_rewards.h"
#include "pushlab/stats/angles.h"

namespace pushlab {

PushEnvironment::PushEnvironment(const Simulator& simulator,
                                 const EpisodeSettings& settings)
    : simulator_(&simulator), settings_(settings) {
  if (settings.horizon < 1 || settings.horizon > kMaxHorizon)
    throw std::invalid_argument("episode horizon out of range");
  for (int j = 1; j < settings.horizon; ++j)
    weights_[j] = std::pow(settings.gamma, settings.horizon - j);
  weights_[settings.horizon] = settings.final_weight;
}

Eigen::Vector3d PushEnvironment::push_command(const Eigen::Vector3d& x) {
  const double planar = std::hypot(x[0], x[1]);
  return {std::atan2(x[1], x[0]) * kDegPerRad,
          std::atan2(x[2], planar) * kDegPerRad, x.norm()};
}

Eigen::Vector3d PushEnvironment::direction(const Eigen::Vector2d& u) {
  const double ca = std::cos(u[1]);
  return {ca * std::cos(u[0]), ca * std::sin(u[0]), std::sin(u[1])};
}

StepReward PushEnvironment::step_reward(const Eigen::Vector3d& x) const {
  const Eigen::Vector3d c = push_command(x);
  const Eigen::Vector3d z = simulator_->standardise(c[0], c[1], c[2]);
  StepReward r;
  r.r_v = simulator_->evaluate(kVisualNet, z);
  if (uses_haptic() && settings_.haptic_force) {
    r.r_h = simulator_->evaluate(kPk1Net, z);
  } else if (uses_haptic()) {
    const RewardSettings& s = simulator_->rewards;
    r.r_h = haptic_reward({simulator_->evaluate(kPk1Net, z),
                           simulator_->evaluate(kPk2Net, z), s.pk_ref[2]},
                          s);
  }
  return r;
}

std::array<double, 2> PushEnvironment::reward_at(
    int j, const Eigen::Vector3d& x) const {
  if (j == settings_.horizon) {
    const Eigen::Vector3d c = push_command(x);
    const double v = weights_[j] *
                     simulator_->evaluate(
                         kVisualNet, simulator_->standardise(c[0], c[1], c[2]));
    return {v, v};
  }
  const StepReward r = step_reward(x);
  // The visual part is the visual-only episode reward (k = [1, 0]).
  return {
      weights_[j] * (settings_.k_visual * r.r_v + settings_.k_haptic * r.r_h),
      weights_[j] * r.r_v};
}

}  // namespace pushlab
