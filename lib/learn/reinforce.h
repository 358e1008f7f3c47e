#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "pushlab/learn/push_environment.h"

namespace pushlab {

// The stochastic policy of Fig. 5.12: a 3-8-2 network (tanh hidden layer,
// linear output) gives the mean push direction; the action is drawn from
// N(mean, sigma^2 I) (Eq. 5.37). Input: the fingertip displacement in mm.
struct PolicyNetwork {
  static constexpr int kIn = 3, kHidden = 8, kOut = 2;
  static constexpr int kParams =
      kHidden * kIn + kHidden + kOut * kHidden + kOut;
  using Params = Eigen::Matrix<double, kParams, 1>;
  // Layout: W1 (8 x 3, column-major), b1, W2 (2 x 8, column-major), b2.
  Params theta = Params::Zero();

  Eigen::Vector2d mean(const Eigen::Vector3d& x) const;
  // grad += d/dtheta log N(u | mean(x), sigma^2 I).
  void add_log_gradient(const Eigen::Vector3d& x, const Eigen::Vector2d& u,
                        double sigma, Params& grad) const;
};

// Table 5.1.
struct ReinforceSettings {
  double sigma = 0.4;
  double learning_rate = 0.005;
  int episodes = 2000;
  double init_range = 1;  // initial parameters U(-init_range, init_range)
};

// One learning run: per episode the episode reward (Eq. 5.36), its visual
// part, the baseline after the episode (Eq. 5.17; for eNAC the regression's
// J of the episode's batch, NaN when the batch made no update) and the
// largest parameter magnitude; and the learned path: the fingertip
// positions x_0 = 0, ..., x_H under the final policy's mean actions.
struct LearningRun {
  std::vector<double> reward, visual, baseline, max_param;
  std::vector<Eigen::Vector3d> path;
};

// Algorithm 2 (episodic REINFORCE) on `env`, all randomness from `seed`.
LearningRun run_reinforce(const PushEnvironment& env,
                          const ReinforceSettings& settings, uint64_t seed);

}  // namespace pushlab
