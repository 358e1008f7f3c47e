#pragma once

// One episode of Algorithms 2 and 3: the fingertip starts near the contact,
// each of the H steps samples a push direction from the Gaussian policy and
// moves 1 step along it; the eligibility sums the log-policy gradients.

#include <Eigen/Core>
#include <vector>

#include "pushlab/learn/push_environment.h"
#include "pushlab/stats/rng.h"

namespace pushlab {

struct EpisodeReturn {
  double reward = 0;  // Eq. 5.36
  double visual = 0;  // its visual part (k = [1, 0])
};

// Policy: mean(x) -> (theta, alpha) in rad, add_log_gradient(x, u, sigma,
// grad), Params. `eligibility` is reset and filled.
template <class Policy>
EpisodeReturn roll_out(const Policy& policy, const PushEnvironment& env,
                       double sigma, Rng& rng,
                       typename Policy::Params& eligibility) {
  const double start_sd = env.settings().start_sd_mm;
  const double step = env.settings().step_mm;
  Eigen::Vector3d x(start_sd * rng.normal(), start_sd * rng.normal(),
                    start_sd * rng.normal());
  eligibility.setZero();
  EpisodeReturn out;
  for (int k = 0; k < env.settings().horizon; ++k) {
    const Eigen::Vector2d mu = policy.mean(x);
    const Eigen::Vector2d u(mu[0] + sigma * rng.normal(),
                            mu[1] + sigma * rng.normal());
    policy.add_log_gradient(x, u, sigma, eligibility);
    x += step * PushEnvironment::direction(u);
    const auto part = env.reward_at(k + 1, x);
    out.reward += part[0];
    out.visual += part[1];
  }
  return out;
}

// The learned path: the policy's noise-free mean action from x = 0, H steps
// (H + 1 points).
template <class Policy>
std::vector<Eigen::Vector3d> mean_path(const Policy& policy,
                                       const PushEnvironment& env) {
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> path{x};
  for (int k = 0; k < env.settings().horizon; ++k) {
    x += env.settings().step_mm * PushEnvironment::direction(policy.mean(x));
    path.push_back(x);
  }
  return path;
}

}  // namespace pushlab
