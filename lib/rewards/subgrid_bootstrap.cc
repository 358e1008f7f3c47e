#include "pushlab/rewards/subgrid_bootstrap.h"

#include <cmath>
#include <random>
#include <vector>

#include "pushlab/stats/resampling.h"
#include "pushlab/stats/summary.h"

namespace pushlab {
namespace {

AxisSpread spread_of(const std::vector<double>& values) {
  return {summarize(values).sd.value_or(0.0), percentile(values, 0.025),
          percentile(values, 0.975)};
}

// Why the optimum of `kind` gets no interval, or "" when it can.
std::string no_interval_reason(const RewardMap& map, RewardKind kind,
                               const std::vector<std::vector<double>>& cells) {
  const RewardOptimum& o = map.optimum[index_of(kind)];
  if (o.subgrid.model == "none") {
    return "no sub-grid fit (too few cells)";
  }
  const size_t ny = map.alphas.size();
  for (int di = -1; di <= 1; ++di) {
    for (int dj = -1; dj <= 1; ++dj) {
      const size_t i = o.grid->i + di, j = o.grid->j + dj;
      if (i >= map.thetas.size() || j >= ny) continue;
      if (cells[i * ny + j].size() == 1) {
        return "a cell of the 3x3 fit has a single push";
      }
    }
  }
  return "";
}

SubgridSpread bootstrap_one(const RewardMap& map, RewardKind kind,
                            long resamples, std::uint64_t seed) {
  const RewardOptimum& o = map.optimum[index_of(kind)];
  // The reward values of each lattice position's pushes.
  std::vector<std::vector<double>> cells(map.thetas.size() * map.alphas.size());
  for (size_t p = 0; p < map.pushes.size(); ++p) {
    if (const auto v = reward_value(map.rewards[p], kind)) {
      cells[map.lattice_index(map.pushes[p].theta_deg, map.pushes[p].alpha_deg)]
          .push_back(*v);
    }
  }
  SubgridSpread spread;
  spread.resamples = resamples;
  spread.seed = seed;
  spread.reason = resamples < 2 ? "fewer than 2 resamples"
                                : no_interval_reason(map, kind, cells);
  if (!spread.reason.empty()) return spread;

  std::mt19937_64 rng(seed);
  const GridValues means = map.values(kind);
  GridValues g = means;
  std::vector<double> xs, ys;
  long same = 0;
  for (long b = 0; b < resamples; ++b) {
    for (size_t c = 0; c < cells.size(); ++c) {
      const std::vector<double>& v = cells[c];
      if (v.size() < 2) continue;  // a single push stays as it is
      double sum = 0;
      for (size_t k = 0; k < v.size(); ++k)
        sum += v[uniform_index(rng, v.size())];
      // The resampled mean's spread about the cell mean, widened by
      // sqrt(n / (n - 1)): a plain resample of n pushes has the variance
      // (n - 1) / n of the mean's, too small for the few repeats of a grid.
      const double n = static_cast<double>(v.size());
      g.z[c] = means.z[c] + std::sqrt(n / (n - 1)) * (sum / n - means.z[c]);
    }
    // Cells with a value keep one in every resample: there is a best.
    const GridPoint best = *global_maximum(g);
    const SubgridOptimum s = subgrid_optimum(g, best.i, best.j);
    xs.push_back(s.x);
    ys.push_back(s.y);
    same += best.i == o.grid->i && best.j == o.grid->j;
  }
  spread.same_cell = static_cast<double>(same) / static_cast<double>(resamples);
  if (o.subgrid.model != "y_only") spread.x = spread_of(xs);
  if (o.subgrid.model != "x_only") spread.y = spread_of(ys);
  return spread;
}

}  // namespace

void add_subgrid_bootstrap(RewardMap& map, long resamples, std::uint64_t seed) {
  for (RewardKind kind : kRewardKinds) {
    RewardOptimum& o = map.optimum[index_of(kind)];
    if (!o.grid) continue;
    o.subgrid.spread = bootstrap_one(map, kind, resamples, seed);
  }
}

}  // namespace pushlab
