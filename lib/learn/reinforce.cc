#include "pushlab/learn/reinforce.h"

#include "pushlab/learn/episode.h"
#include "pushlab/stats/rng.h"

namespace pushlab {
namespace {

using Hidden = Eigen::Matrix<double, PolicyNetwork::kHidden, 1>;
using W1 = Eigen::Matrix<double, PolicyNetwork::kHidden, PolicyNetwork::kIn>;
using W2 = Eigen::Matrix<double, PolicyNetwork::kOut, PolicyNetwork::kHidden>;
constexpr int kB1 = PolicyNetwork::kHidden * PolicyNetwork::kIn;
constexpr int kW2 = kB1 + PolicyNetwork::kHidden;
constexpr int kB2 = kW2 + PolicyNetwork::kOut * PolicyNetwork::kHidden;

}  // namespace

Eigen::Vector2d PolicyNetwork::mean(const Eigen::Vector3d& x) const {
  const Eigen::Map<const W1> w1(theta.data());
  const Eigen::Map<const Hidden> b1(theta.data() + kB1);
  const Eigen::Map<const W2> w2(theta.data() + kW2);
  const Eigen::Map<const Eigen::Vector2d> b2(theta.data() + kB2);
  const Hidden h = (w1 * x + b1).array().tanh().matrix();
  return w2 * h + b2;
}

void PolicyNetwork::add_log_gradient(const Eigen::Vector3d& x,
                                     const Eigen::Vector2d& u, double sigma,
                                     Params& grad) const {
  const Eigen::Map<const W1> w1(theta.data());
  const Eigen::Map<const Hidden> b1(theta.data() + kB1);
  const Eigen::Map<const W2> w2(theta.data() + kW2);
  const Eigen::Map<const Eigen::Vector2d> b2(theta.data() + kB2);
  const Hidden h = (w1 * x + b1).array().tanh().matrix();
  // d log N / d mean = (u - mean) / sigma^2, then back through the layers.
  const Eigen::Vector2d delta = (u - (w2 * h + b2)) / (sigma * sigma);
  const Hidden gh =
      ((w2.transpose() * delta).array() * (1 - h.array().square())).matrix();
  Eigen::Map<W1>(grad.data()) += gh * x.transpose();
  Eigen::Map<Hidden>(grad.data() + kB1) += gh;
  Eigen::Map<W2>(grad.data() + kW2) += delta * h.transpose();
  Eigen::Map<Eigen::Vector2d>(grad.data() + kB2) += delta;
}

LearningRun run_reinforce(const PushEnvironment& env,
                          const ReinforceSettings& s, uint64_t seed) {
  Rng rng(seed);
  PolicyNetwork policy;
  for (int i = 0; i < PolicyNetwork::kParams; ++i)
    policy.theta[i] = rng.uniform(-s.init_range, s.init_range);

  LearningRun run;
  run.reward.reserve(s.episodes);
  run.visual.reserve(s.episodes);
  run.baseline.reserve(s.episodes);
  run.max_param.reserve(s.episodes);
  double b = 0;
  PolicyNetwork::Params e;
  for (int j = 1; j <= s.episodes; ++j) {
    const EpisodeReturn episode = roll_out(policy, env, s.sigma, rng, e);
    const double r = episode.reward, visual = episode.visual;
    // Algorithm 2: the baseline takes this episode in first (Eq. 5.17).
    b += (r - b) / j;
    policy.theta += s.learning_rate * (r - b) * e;
    run.reward.push_back(r);
    run.visual.push_back(visual);
    run.baseline.push_back(b);
    run.max_param.push_back(policy.theta.cwiseAbs().maxCoeff());
  }
  run.path = mean_path(policy, env);
  return run;
}

}  // namespace pushlab
