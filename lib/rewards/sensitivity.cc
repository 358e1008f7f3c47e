#include "pushlab/rewards/sensitivity.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace pushlab {
namespace {

const char* const kElement[3] = {"pk1", "pk2", "pk4"};

bool same_cell(const std::optional<GridPoint>& a,
               const std::optional<GridPoint>& b) {
  if (!a || !b) return !a && !b;
  return a->i == b->i && a->j == b->j;
}

// Grid steps between two cells (Chebyshev distance of their indices).
long steps(const GridPoint& a, const GridPoint& b) {
  const long di = static_cast<long>(a.i) - static_cast<long>(b.i);
  const long dj = static_cast<long>(a.j) - static_cast<long>(b.j);
  return std::max(std::labs(di), std::labs(dj));
}

}  // namespace

std::vector<PkRefMember> pk_ref_family(const RewardSettings& base,
                                       std::optional<double> mean_pk1) {
  std::vector<PkRefMember> family;
  family.push_back({"base",
                    fmt::format("pK' = [{:g}, {:g}, {:g}]", base.pk_ref[0],
                                base.pk_ref[1], base.pk_ref[2]),
                    base.pk_ref});
  for (int k = 0; k < 3; ++k) {
    const double v = base.pk_ref[k];
    const double step =
        v != 0 ? 0.25 * std::fabs(v) : 0.25 * base.pk_weights[k];
    for (int sign : {+1, -1}) {
      PkRefMember m;
      m.pk_ref = base.pk_ref;
      m.pk_ref[k] = v + sign * step;
      m.name = fmt::format("{}_{}25", kElement[k], sign > 0 ? "plus" : "minus");
      m.description =
          fmt::format("{}' {} 25 %{} = {:g}", kElement[k], sign > 0 ? "+" : "−",
                      v != 0 ? "" : " of w", m.pk_ref[k]);
      family.push_back(m);
    }
  }
  if (mean_pk1) {
    PkRefMember m;
    m.pk_ref = base.pk_ref;
    m.pk_ref[0] = *mean_pk1;
    m.name = "pk1_mean";
    m.description = fmt::format("pk1' = mean pk1 = {:.4g}", *mean_pk1);
    family.push_back(m);
  }
  return family;
}

std::vector<SensitivityResult> pk_ref_sensitivity(const RewardMap& base) {
  std::optional<double> mean_pk1;
  double sum = 0;
  long n = 0;
  for (size_t i = 0; i < base.pushes.size(); ++i) {
    // The pushes R_H uses, so the mean is of the same sample.
    if (!base.rewards[i].r_h) continue;
    sum += *base.pushes[i].pk1;
    ++n;
  }
  if (n > 0) mean_pk1 = sum / static_cast<double>(n);

  const auto& base_best = base.optimum[index_of(RewardKind::kCombined)].grid;
  std::vector<SensitivityResult> results;
  for (const PkRefMember& member : pk_ref_family(base.settings, mean_pk1)) {
    RewardSettings s = base.settings;
    s.pk_ref = member.pk_ref;
    SensitivityResult r{member,
                        compute_reward_map(base.pushes, s, base.distance_mm)};
    const auto& h = r.map.optimum[index_of(RewardKind::kHaptic)];
    r.haptic_moved =
        !same_cell(h.grid, base.optimum[index_of(RewardKind::kHaptic)].grid);
    const auto& best = r.map.optimum[index_of(RewardKind::kCombined)].grid;
    r.combined_moved = !same_cell(best, base_best);
    if (best && base_best) r.combined_shift = steps(*best, *base_best);
    for (const GridPoint& p : h.local_maxima) {
      if (base_best && steps(p, *base_best) <= 1) {
        r.haptic_maximum_near_base_best = true;
      }
    }
    results.push_back(std::move(r));
  }
  return results;
}

}  // namespace pushlab
