#include "pushlab/learn/enac.h"

#include <cmath>
#include <limits>

#include "pushlab/learn/episode.h"
#include "pushlab/learn/policy_gradient.h"
#include "pushlab/stats/rng.h"

namespace pushlab {

LinearPolicy::Features LinearPolicy::features(const Eigen::Vector3d& x) {
  Features f;
  f << x[0] * x[0], x[1] * x[1], x[2] * x[2], x[0] * x[1], x[0] * x[2],
      x[1] * x[2], x[0], x[1], x[2], 1;
  return f;
}

Eigen::Vector2d LinearPolicy::mean(const Eigen::Vector3d& x) const {
  const Eigen::Map<const Eigen::Matrix<double, kFeatures, kOut>> t(
      theta.data());
  return t.transpose() * features(x);
}

void LinearPolicy::add_log_gradient(const Eigen::Vector3d& x,
                                    const Eigen::Vector2d& u, double sigma,
                                    Params& grad) const {
  const Features f = features(x);
  const Eigen::Map<const Eigen::Matrix<double, kFeatures, kOut>> t(
      theta.data());
  const Eigen::Vector2d delta = (u - t.transpose() * f) / (sigma * sigma);
  Eigen::Map<Eigen::Matrix<double, kFeatures, kOut>>(grad.data()) +=
      f * delta.transpose();
}

LearningRun run_enac(const PushEnvironment& env, const EnacSettings& s,
                     uint64_t seed) {
  Rng rng(seed);
  LinearPolicy policy;
  const double nan = std::numeric_limits<double>::quiet_NaN();

  LearningRun run;
  run.reward.reserve(s.episodes);
  run.visual.reserve(s.episodes);
  run.baseline.reserve(s.episodes);
  run.max_param.reserve(s.episodes);
  Eigen::MatrixXd eligibility(s.rollouts, LinearPolicy::kParams);
  Eigen::VectorXd returns(s.rollouts);
  LinearPolicy::Params e;
  int in_batch = 0;
  for (int j = 1; j <= s.episodes; ++j) {
    const EpisodeReturn episode = roll_out(policy, env, s.sigma, rng, e);
    const double r = episode.reward, visual = episode.visual;
    eligibility.row(in_batch) = e.transpose();
    returns[in_batch] = r;
    ++in_batch;
    run.reward.push_back(r);
    run.visual.push_back(visual);
    run.baseline.push_back(nan);
    run.max_param.push_back(policy.theta.cwiseAbs().maxCoeff());
    if (in_batch == s.rollouts) {
      const NaturalGradient g = enac_natural_gradient(eligibility, returns);
      double scale = s.learning_rate;
      if (s.fisher_step) {
        const double norm2 = (eligibility * g.w).squaredNorm() / s.rollouts;
        scale = norm2 > 0 ? s.learning_rate / std::sqrt(norm2) : 0.0;
      }
      policy.theta += scale * g.w;
      for (int i = 0; i < s.rollouts; ++i)
        run.baseline[run.baseline.size() - 1 - i] = g.J;
      run.max_param.back() = policy.theta.cwiseAbs().maxCoeff();
      in_batch = 0;
    }
  }
  run.path = mean_path(policy, env);
  return run;
}

}  // namespace pushlab
