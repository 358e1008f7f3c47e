// The features surrogate of the direction search (docs/methods.md 10): the
// Monte Carlo reward of Gaussian features against closed forms, the reward
// of features against the push's own reward, and the features surrogate
// against the reward GP where the reward is linear in one feature.

#include <gtest/gtest.h>

#include <cmath>

#include "pushlab/rewards/direction_lattice.h"
#include "pushlab/rewards/direction_search.h"
#include "pushlab/rewards/feature_reward.h"
#include "pushlab/rewards/push_rewards.h"
#include "pushlab/rewards/reward_settings.h"
#include "pushlab/stats/reward_draws.h"

namespace pushlab {
namespace {

Eigen::VectorXd one(double v) { return Eigen::VectorXd::Constant(1, v); }

TEST(RewardDraws, ExpectedQuadraticRewardIsTheClosedForm) {
  // R = (x - a)^2 of one feature x = f + e, f ~ N(mu, s^2), e ~ N(0, sg^2):
  // E[R] = (mu - a)^2 + s^2 + sg^2 exactly (the draws are moment-matched),
  // and g(f) = (f - a)^2 + sg^2 has sd sqrt(4 (mu - a)^2 s^2 + 2 s^4).
  const double mu = 1.5, a = 0.5, s = 0.4, sg = 0.3;
  const FeatureReward r = [a](const double* x) {
    return (x[0] - a) * (x[0] - a);
  };
  const CommonDraws d = common_draws(1, 4000, 64, 7);
  const RewardPosterior p = reward_posterior(one(mu), one(s), one(sg), d, r);
  EXPECT_NEAR(p.mean, (mu - a) * (mu - a) + s * s + sg * sg, 1e-12);
  const double sd =
      std::sqrt(4 * (mu - a) * (mu - a) * s * s + 2 * s * s * s * s);
  EXPECT_NEAR(p.sd, sd,
              0.04 * sd);  // Monte Carlo: the 4th moment is not matched
  // Without latent uncertainty, the expected reward of one push at f = mu.
  EXPECT_NEAR(expected_push_reward(one(mu), one(sg), d.noise, r),
              (mu - a) * (mu - a) + sg * sg, 1e-12);
  const RewardPosterior known =
      reward_posterior(one(mu), one(0), one(sg), d, r);
  EXPECT_NEAR(known.sd, 0, 1e-12);
  EXPECT_NEAR(monte_carlo_improvement(known, 1.0),
              (mu - a) * (mu - a) + sg * sg - 1.0, 1e-12);
}

TEST(RewardDraws, LinearRewardOfTwoFeaturesIsExact) {
  // R = 2 x0 - 3 x1: mean 2 mu0 - 3 mu1 exactly, sd of g sqrt(4 s0^2 +
  // 9 s1^2) and one push's sd sqrt(4 sg0^2 + 9 sg1^2) up to the sample
  // correlation of the two features' draws.
  const FeatureReward r = [](const double* x) { return 2 * x[0] - 3 * x[1]; };
  const CommonDraws d = common_draws(2, 4000, 400, 3);
  Eigen::Vector2d mu(1, -2), s(0.5, 0.2), sg(0.1, 0.7);
  const RewardPosterior p = reward_posterior(mu, s, sg, d, r);
  EXPECT_NEAR(p.mean, 2 * 1 - 3 * -2, 1e-12);
  EXPECT_NEAR(p.sd, std::sqrt(4 * 0.25 + 9 * 0.04), 0.03);
  EXPECT_NEAR(p.push_sd, std::sqrt(4 * 0.01 + 9 * 0.49), 0.05);
}

TEST(FeatureReward, HapticRewardOfFeaturesByHand) {
  RewardSettings s = thesis_reward_settings("yaw");
  // pK - pK' = (3 w1, 4 w2, 0): R_H = -5; R_V = 0.2 along the axis.
  PushRow p;
  p.pk1 = s.pk_ref[0] + 3 * s.pk_weights[0];
  p.pk2 = s.pk_ref[1] + 4 * s.pk_weights[1];
  p.pk4 = s.pk_ref[2];
  p.vr = {0.2 * s.axis[0], 0.2 * s.axis[1], 0.2 * s.axis[2]};
  const auto haptic = push_features(p, s, RewardKind::kHaptic);
  ASSERT_TRUE(haptic);
  EXPECT_NEAR(reward_of_features(RewardKind::kHaptic, s)(haptic->data()), -5,
              1e-12);
  const auto combined = push_features(p, s, RewardKind::kCombined);
  ASSERT_TRUE(combined);
  EXPECT_NEAR((*combined)[0], 0.2, 1e-12);
  EXPECT_NEAR(reward_of_features(RewardKind::kCombined, s)(combined->data()),
              s.w_h * -5 + s.w_v * 0.2, 1e-12);
  EXPECT_EQ(reward_features(RewardKind::kCombined).size(), 4u);
  p.pk2.reset();
  EXPECT_FALSE(push_features(p, s, RewardKind::kHaptic));
  EXPECT_TRUE(push_features(p, s, RewardKind::kVisual));
}

// Pushes of a feature y(theta, alpha) with repeats and noise (fixed values),
// the reward 2 y + 1.
SearchObservations linear_observations() {
  SearchObservations o;
  const double cmd[][2] = {{0, 0},   {-30, 15}, {30, -30}, {-60, 0},
                           {15, 30}, {-30, 15}, {0, 0},    {45, -45}};
  const double y[] = {0.1, 0.9, -0.4, 0.3, 0.2, 1.1, 0.05, -0.6};
  o.commands.resize(8, 3);
  o.features.resize(8, 1);
  o.rewards.resize(8);
  for (int i = 0; i < 8; ++i) {
    o.commands.row(i) << cmd[i][0], cmd[i][1], 8;
    o.features(i, 0) = y[i];
    o.rewards[i] = 2 * y[i] + 1;
  }
  o.feature_names = {"y"};
  o.reward_of_features = [](const double* f) { return 2 * f[0] + 1; };
  return o;
}

TEST(FeatureSurrogate, LinearRewardGivesTheRewardGpsBelief) {
  // A reward 2 y + 1 linear in one feature: the feature's GP is the reward
  // GP scaled (the marginal likelihood over the length scales and lambda is
  // the same up to a constant), so the believed means are 2 mu + 1 and the
  // sds 2 s, and UCB picks the same cells.
  const DirectionLattice lattice =
      make_lattice({-60, 60, 15}, {-60, 30, 15}, {8, 8, 0});
  const SearchObservations obs = linear_observations();
  SearchSettings s;
  s.rule = AcquisitionRule::kUpperConfidenceBound;
  s.batch = 3;
  s.best_draws = 0;
  s.surrogate = SurrogateKind::kReward;
  const DirectionSearch reward = search_directions(obs, lattice, s);
  s.surrogate = SurrogateKind::kFeatures;
  const DirectionSearch features = search_directions(obs, lattice, s);
  ASSERT_EQ(features.gps.size(), 1u);
  const GpHyperparameters& hr = reward.gps[0].hyperparameters();
  const GpHyperparameters& hf = features.gps[0].hyperparameters();
  for (int k = 0; k < 2; ++k)
    EXPECT_NEAR(hf.length_scales[k], hr.length_scales[k],
                1e-6 * hr.length_scales[k]);
  EXPECT_NEAR(2 * hf.noise_sd, hr.noise_sd, 1e-6 * hr.noise_sd);
  for (size_t c = 0; c < lattice.size(); ++c) {
    EXPECT_NEAR(features.cells[c].mean, reward.cells[c].mean, 1e-6);
    EXPECT_NEAR(features.cells[c].sd, reward.cells[c].sd, 1e-6);
  }
  ASSERT_EQ(features.suggestions.size(), 3u);
  for (size_t k = 0; k < 3; ++k)
    EXPECT_EQ(features.suggestions[k].cell, reward.suggestions[k].cell);
  EXPECT_EQ(features.best.cell, reward.best.cell);
}

TEST(FeatureSurrogate, BelievesTheExpectedRewardOfAPushNotOfTheMeanFeature) {
  // R = -|y|: a feature whose mean is 0 at theta = 0 and grows by 0.1 per
  // 15 deg, pushed with noise sd 1 at every cell many times. The expected
  // reward of one push, -E|y + e|, is best where the mean is 0 and there
  // is about -sqrt(2/pi) = -0.80, not the -0 of the mean feature.
  const DirectionLattice lattice =
      make_lattice({-60, 60, 15}, {0, 0, 0}, {8, 8, 0});
  SearchObservations o;
  const int repeats = 400;
  const auto n = static_cast<Eigen::Index>(lattice.size()) * repeats;
  o.commands.resize(n, 3);
  o.features.resize(n, 1);
  o.rewards.resize(n);
  const CommonDraws noise = common_draws(1, repeats, 1, 11);
  for (size_t c = 0; c < lattice.size(); ++c)
    for (int k = 0; k < repeats; ++k) {
      const auto i = static_cast<Eigen::Index>(c) * repeats + k;
      o.commands.row(i) = lattice.command(c).transpose();
      o.features(i, 0) = lattice.command(c)[0] / 150 + noise.latent(k, 0);
      o.rewards[i] = -std::fabs(o.features(i, 0));
    }
  o.feature_names = {"y"};
  o.reward_of_features = [](const double* f) { return -std::fabs(f[0]); };
  SearchSettings s;
  s.best_draws = 0;
  // Over K noise draws, the mean of |m + e_k| is flat for |m| below the
  // smallest |e_k|, which for the default 32 exceeds the 0.1 between
  // cells here: enough draws that the cells' 0.004 differences show.
  s.noise_draws = 256;
  const DirectionSearch search = search_directions(o, lattice, s);
  EXPECT_EQ(lattice.command(search.best.cell)[0], 0);
  EXPECT_NEAR(search.gps[0].hyperparameters().noise_sd, 1, 0.05);
  EXPECT_NEAR(search.best.mean, -std::sqrt(2 / M_PI), 0.04);
}

}  // namespace
}  // namespace pushlab
