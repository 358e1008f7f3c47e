#pragma once

#include <Eigen/Core>

namespace pushlab {

// The gradient estimators of section 5.3.3 over m episodes: row i of
// `eligibility` is episode i's sum of log-policy gradients
// e_i = sum_k grad log pi(u_k | x_k), returns[i] its episode reward R_i.

// Eq. 5.18 with a constant baseline b: < e_i (R_i - b) >.
Eigen::VectorXd reinforce_gradient(const Eigen::MatrixXd& eligibility,
                                   const Eigen::VectorXd& returns,
                                   double baseline);

// Episodic natural actor-critic (Eqs. 5.32-5.34): [w; J] = least squares
// of R_i on [e_i, 1]; w is the natural gradient, J the value of the start.
struct NaturalGradient {
  Eigen::VectorXd w;
  double J = 0;
};
NaturalGradient enac_natural_gradient(const Eigen::MatrixXd& eligibility,
                                      const Eigen::VectorXd& returns);
// The same through Algorithm 3's Fisher matrix, vanilla gradient and
// optimal baseline (equal to the least squares when F is invertible).
NaturalGradient enac_natural_gradient_fisher(const Eigen::MatrixXd& eligibility,
                                             const Eigen::VectorXd& returns);

}  // namespace pushlab
