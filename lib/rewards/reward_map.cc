#include "pushlab/rewards/reward_map.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace pushlab {

const RewardNames& reward_names(RewardKind kind) {
  // By index_of(kind).
  static const RewardNames names[] = {
      {"haptic", "R_H", "haptic reward R_H", "haptic_reward"},
      {"visual", "R_V", "visual reward R_V", "visual_reward"},
      {"combined", "R_total", "combined reward R_total", "combined_reward"}};
  return names[index_of(kind)];
}

const char* reward_key(RewardKind kind) { return reward_names(kind).key; }

GridValues RewardMap::values(RewardKind kind) const {
  GridValues g;
  g.x = thetas;
  g.y = alphas;
  g.z.assign(thetas.size() * alphas.size(),
             std::numeric_limits<double>::quiet_NaN());
  for (const RewardCell& c : cells) {
    const auto& s = c.reward[index_of(kind)];
    if (!s.mean) continue;
    const size_t i =
        std::lower_bound(thetas.begin(), thetas.end(), c.theta_deg) -
        thetas.begin();
    const size_t j =
        std::lower_bound(alphas.begin(), alphas.end(), c.alpha_deg) -
        alphas.begin();
    g.z[i * alphas.size() + j] = *s.mean;
  }
  return g;
}

RewardMap compute_reward_map(std::vector<PushRow> pushes,
                             const RewardSettings& settings,
                             double distance_mm) {
  RewardMap m;
  m.distance_mm = distance_mm;
  m.settings = settings;
  m.pushes = std::move(pushes);
  // Cells keyed by the commanded angles exactly: they are set values, not
  // measurements, so equal commands compare equal.
  std::map<std::pair<double, double>, std::array<std::vector<double>, 3>>
      samples;
  std::map<std::pair<double, double>, long> counts;
  for (const PushRow& p : m.pushes) {
    const PushRewards r = push_rewards(p, settings);
    m.rewards.push_back(r);
    const std::pair<double, double> key{p.theta_deg, p.alpha_deg};
    ++counts[key];
    auto& s = samples[key];
    const std::optional<double> values[3] = {r.r_h, r.r_v, r.r_total};
    for (int k = 0; k < 3; ++k) {
      if (!values[k]) continue;
      s[k].push_back(*values[k]);
      ++m.used[k];
    }
  }
  for (const auto& [key, n] : counts) {
    RewardCell c;
    c.theta_deg = key.first;
    c.alpha_deg = key.second;
    c.n = n;
    for (int k = 0; k < 3; ++k) c.reward[k] = summarize(samples[key][k]);
    m.cells.push_back(c);
    m.thetas.push_back(key.first);
    m.alphas.push_back(key.second);
  }
  for (auto* axis : {&m.thetas, &m.alphas}) {
    std::sort(axis->begin(), axis->end());
    axis->erase(std::unique(axis->begin(), axis->end()), axis->end());
  }
  for (RewardKind kind : kRewardKinds) {
    const GridValues g = m.values(kind);
    RewardOptimum& o = m.optimum[index_of(kind)];
    o.grid = global_maximum(g);
    o.local_maxima = local_maxima(g);
    if (o.grid) o.subgrid = subgrid_optimum(g, o.grid->i, o.grid->j);
  }
  return m;
}

std::vector<double> push_distances(const std::vector<PushRow>& rows) {
  std::vector<double> d;
  for (const PushRow& p : rows) d.push_back(p.distance_mm);
  std::sort(d.begin(), d.end());
  d.erase(std::unique(d.begin(), d.end()), d.end());
  return d;
}

std::vector<PushRow> pushes_at(const std::vector<PushRow>& rows,
                               double distance_mm) {
  std::vector<PushRow> out;
  for (const PushRow& p : rows) {
    if (p.distance_mm == distance_mm) out.push_back(p);
  }
  return out;
}

}  // namespace pushlab
