#pragma once

// The reward of a push direction from the posterior of the features it is
// computed from (docs/methods.md section 10, "features surrogate"): each
// feature has a latent value f_i ~ N(mu_i, s_i^2) (its GP's posterior) and a
// push observes f_i + e_i, e_i ~ N(0, sigma_i^2); the reward R is any
// function of the pushed features. Integrals by Monte Carlo over common
// random numbers, the same draws at every direction, so that directions are
// compared without noise of their own draws.

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <vector>

namespace pushlab {

// The reward of one push's features (f[0..features-1]).
using FeatureReward = std::function<double(const double* features)>;

// Standard normals for `features` features: `latent` draws of the latent
// values and `noise` draws of one push's noise, antithetic (each draw's
// negative is a draw too) and each column scaled to sd 1 exactly, so that
// a reward linear or quadratic in the features has its expectation without
// Monte Carlo error and one symmetric about a point is best there.
struct CommonDraws {
  Eigen::MatrixXd latent;  // latent x features
  Eigen::MatrixXd noise;   // noise x features
};
CommonDraws common_draws(int features, int latent, int noise, uint64_t seed);

// At one direction, g(f) = E_e[R(f + e)] is the expected reward of one push
// given the latent features f; its posterior is that of f.
struct RewardPosterior {
  double mean = 0;     // E_f[g(f)]: the expected reward of a push there
  double sd = 0;       // sd_f[g(f)]: what is not known of it
  double push_sd = 0;  // sqrt(E_f Var_e[R(f + e)]): one push's own scatter
  std::vector<double> given_latent;  // g at each latent draw
};
RewardPosterior reward_posterior(const Eigen::VectorXd& mean,
                                 const Eigen::VectorXd& latent_sd,
                                 const Eigen::VectorXd& noise_sd,
                                 const CommonDraws& draws,
                                 const FeatureReward& reward);

// g(f) = E_e[R(f + e)] at one latent value f, over the noise draws.
double expected_push_reward(const Eigen::VectorXd& latent,
                            const Eigen::VectorXd& noise_sd,
                            const Eigen::MatrixXd& noise_draws,
                            const FeatureReward& reward);

// The first `pairs` antithetic pairs of draws made by common_draws (rows i
// and half + i), each column rescaled to sd 1: fewer noise draws for the
// thousands of joint draws of the believed best's interval.
Eigen::MatrixXd antithetic_subset(const Eigen::MatrixXd& draws, int pairs);

// E_f[max(0, g(f) - threshold)] over the latent draws.
double monte_carlo_improvement(const RewardPosterior& posterior,
                               double threshold);

}  // namespace pushlab
