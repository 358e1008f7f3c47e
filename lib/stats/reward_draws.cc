#include "pushlab/stats/reward_draws.h"

#include <algorithm>
#include <cmath>

#include "pushlab/stats/rng.h"

namespace pushlab {
namespace {

// Antithetic rows (the second half the first's negatives, a zero row when
// the count is odd), every column scaled to sample sd 1 (divisor n): the
// draws are symmetric, so a reward even in a feature about a point is
// judged best there by the draws too, and means and variances are exact.
Eigen::MatrixXd symmetric_normals(Eigen::Index rows, Eigen::Index cols,
                                  Rng& rng) {
  Eigen::MatrixXd z = Eigen::MatrixXd::Zero(rows, cols);
  const Eigen::Index half = rows / 2;
  for (Eigen::Index i = 0; i < half; ++i)
    for (Eigen::Index j = 0; j < cols; ++j) z(i, j) = rng.normal();
  z.middleRows(half, half) = -z.topRows(half);
  for (Eigen::Index j = 0; j < cols && half > 0; ++j)
    z.col(j) /= std::sqrt(z.col(j).squaredNorm() / static_cast<double>(rows));
  return z;
}

}  // namespace

CommonDraws common_draws(int features, int latent, int noise, uint64_t seed) {
  Rng rng(seed);
  CommonDraws d;
  d.latent = symmetric_normals(latent, features, rng);
  d.noise = symmetric_normals(noise, features, rng);
  return d;
}

double expected_push_reward(const Eigen::VectorXd& latent,
                            const Eigen::VectorXd& noise_sd,
                            const Eigen::MatrixXd& noise_draws,
                            const FeatureReward& reward) {
  const Eigen::Index draws = noise_draws.rows();
  // The features of one push in a plain buffer: this is the inner loop of
  // every acquisition and interval.
  const Eigen::Index f = latent.size();
  std::vector<double> pushed(static_cast<size_t>(f));
  double sum = 0;
  for (Eigen::Index k = 0; k < draws; ++k) {
    for (Eigen::Index i = 0; i < f; ++i)
      pushed[static_cast<size_t>(i)] =
          latent[i] + noise_sd[i] * noise_draws(k, i);
    sum += reward(pushed.data());
  }
  return sum / static_cast<double>(draws);
}

RewardPosterior reward_posterior(const Eigen::VectorXd& mean,
                                 const Eigen::VectorXd& latent_sd,
                                 const Eigen::VectorXd& noise_sd,
                                 const CommonDraws& draws,
                                 const FeatureReward& reward) {
  const Eigen::Index m = draws.latent.rows(), k = draws.noise.rows();
  const Eigen::Index f = mean.size();
  RewardPosterior p;
  p.given_latent.resize(static_cast<size_t>(m));
  // noise_sd x noise draws, once for all latent draws.
  const Eigen::MatrixXd noise = draws.noise * noise_sd.asDiagonal();  // k x f
  std::vector<double> latent(static_cast<size_t>(f)),
      pushed(static_cast<size_t>(f));
  double within = 0;
  for (Eigen::Index j = 0; j < m; ++j) {
    for (Eigen::Index i = 0; i < f; ++i)
      latent[static_cast<size_t>(i)] =
          mean[i] + latent_sd[i] * draws.latent(j, i);
    double sum = 0, sum2 = 0;
    for (Eigen::Index r = 0; r < k; ++r) {
      for (Eigen::Index i = 0; i < f; ++i)
        pushed[static_cast<size_t>(i)] =
            latent[static_cast<size_t>(i)] + noise(r, i);
      const double v = reward(pushed.data());
      sum += v;
      sum2 += v * v;
    }
    const double g = sum / static_cast<double>(k);
    p.given_latent[static_cast<size_t>(j)] = g;
    within += std::max(0.0, sum2 / static_cast<double>(k) - g * g);
  }
  double sum = 0, sum2 = 0;
  for (double g : p.given_latent) sum += g, sum2 += g * g;
  p.mean = sum / static_cast<double>(m);
  p.sd =
      std::sqrt(std::max(0.0, sum2 / static_cast<double>(m) - p.mean * p.mean));
  p.push_sd = std::sqrt(within / static_cast<double>(m));
  return p;
}

Eigen::MatrixXd antithetic_subset(const Eigen::MatrixXd& draws, int pairs) {
  const Eigen::Index half = draws.rows() / 2;
  const Eigen::Index p = std::min<Eigen::Index>(pairs, half);
  if (p == half) return draws;
  Eigen::MatrixXd z(2 * p, draws.cols());
  z.topRows(p) = draws.topRows(p);
  z.bottomRows(p) = -draws.topRows(p);
  for (Eigen::Index j = 0; j < z.cols(); ++j)
    z.col(j) /= std::sqrt(z.col(j).squaredNorm() / static_cast<double>(2 * p));
  return z;
}

double monte_carlo_improvement(const RewardPosterior& posterior,
                               double threshold) {
  double sum = 0;
  for (double g : posterior.given_latent) sum += std::max(0.0, g - threshold);
  return posterior.given_latent.empty()
             ? 0
             : sum / static_cast<double>(posterior.given_latent.size());
}

}  // namespace pushlab
