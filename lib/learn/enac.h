#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "pushlab/learn/reinforce.h"

namespace pushlab {

// The eNAC policy (Eq. 5.38): u ~ N(theta^T x_f, sigma^2 I) with the
// quadratic features x_f = [x1^2, x2^2, x3^2, x1x2, x1x3, x2x3, x1, x2, x3, 1].
struct LinearPolicy {
  static constexpr int kFeatures = 10, kOut = 2;
  static constexpr int kParams = kFeatures * kOut;
  using Features = Eigen::Matrix<double, kFeatures, 1>;
  using Params = Eigen::Matrix<double, kParams, 1>;
  // theta as a 10 x 2 matrix, column-major.
  Params theta = Params::Zero();

  static Features features(const Eigen::Vector3d& x);
  Eigen::Vector2d mean(const Eigen::Vector3d& x) const;
  void add_log_gradient(const Eigen::Vector3d& x, const Eigen::Vector2d& u,
                        double sigma, Params& grad) const;
};

// Table 5.2.
struct EnacSettings {
  double sigma = 0.2;
  double learning_rate = 0.5;
  int rollouts = 50;  // episodes per update
  int episodes = 1000;
  // Step theta += alpha w / sqrt(w^T F w) (F: the batch's Fisher matrix
  // <e e^T>), a step of fixed size alpha in the policy's own metric. The
  // plain Eq. 5.28 step theta += alpha w barely moves the policy at the
  // thesis's alpha = 0.5: |alpha w| ~ alpha sigma^2 / H dJ/du, about 1e-3 rad
  // per update on this task.
  bool fisher_step = true;
};

// Algorithm 3 (episodic natural actor-critic) from theta = 0 (the mean push
// straight along x1), all randomness from `seed`. A trailing batch of fewer
// than `rollouts` episodes is rolled out but makes no update.
LearningRun run_enac(const PushEnvironment& env, const EnacSettings& settings,
                     uint64_t seed);

}  // namespace pushlab
