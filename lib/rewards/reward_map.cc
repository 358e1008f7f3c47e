#include "pushlab/rewards/reward_map.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>

namespace pushlab {

const RewardNames& reward_names(RewardKind kind) {
  // By index_of(kind).
  static const RewardNames names[] = {
      {"haptic", "R_H", "haptic reward R_H", "haptic_reward",
       "pk1, pk2 and pk4"},
      {"visual", "R_V", "visual reward R_V", "visual_reward", "V_r"},
      {"combined", "R_total", "combined reward R_total", "combined_reward",
       "R_H and R_V"}};
  return names[index_of(kind)];
}

const char* reward_key(RewardKind kind) { return reward_names(kind).key; }

size_t RewardMap::lattice_index(double theta_deg, double alpha_deg) const {
  const size_t i = std::lower_bound(thetas.begin(), thetas.end(), theta_deg) -
                   thetas.begin();
  const size_t j = std::lower_bound(alphas.begin(), alphas.end(), alpha_deg) -
                   alphas.begin();
  return i * alphas.size() + j;
}

namespace {

// The lattice of a map with `value` of each cell, NaN elsewhere.
GridValues lattice_of(
    const RewardMap& m,
    const std::function<std::optional<double>(const RewardCell&)>& value) {
  GridValues g;
  g.x = m.thetas;
  g.y = m.alphas;
  g.z.assign(m.thetas.size() * m.alphas.size(),
             std::numeric_limits<double>::quiet_NaN());
  for (const RewardCell& c : m.cells) {
    if (const auto v = value(c))
      g.z[m.lattice_index(c.theta_deg, c.alpha_deg)] = *v;
  }
  return g;
}

}  // namespace

GridValues RewardMap::values(RewardKind kind) const {
  return lattice_of(*this, [kind](const RewardCell& c) {
    return c.reward[index_of(kind)].mean;
  });
}

GridValues RewardMap::commanded() const {
  return lattice_of(*this, [](const RewardCell& c) {
    return std::optional<double>(static_cast<double>(c.n));
  });
}

std::optional<double> reward_value(const PushRewards& rewards,
                                   RewardKind kind) {
  switch (kind) {
    case RewardKind::kHaptic:
      return rewards.r_h;
    case RewardKind::kVisual:
      return rewards.r_v;
    default:
      return rewards.r_total;
  }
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
    for (RewardKind kind : kRewardKinds) {
      const std::optional<double> v = reward_value(r, kind);
      if (!v) continue;
      s[index_of(kind)].push_back(*v);
      ++m.used[index_of(kind)];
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
  const GridValues grid = m.commanded();
  for (RewardKind kind : kRewardKinds) {
    const GridValues g = m.values(kind);
    RewardOptimum& o = m.optimum[index_of(kind)];
    o.grid = global_maximum(g);
    o.local_maxima = local_maxima(g);
    mark_border(o.local_maxima, grid);
    if (o.grid) {
      o.grid->on_border = on_grid_border(grid, o.grid->i, o.grid->j);
      o.subgrid = subgrid_optimum(g, o.grid->i, o.grid->j);
    }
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
