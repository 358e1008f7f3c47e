// lib/rewards, lib/stats and the display surface of lib/report on cases
// worked out by hand: the rewards of docs/methods.md section 2, grid maxima,
// the sub-grid quadratic fit and its bootstrap, cells on the grid's border,
// cells without a value, Pearson r and covariance.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "pushlab/io/input_error.h"
#include "pushlab/report/surface.h"
#include "pushlab/rewards/grid_maxima.h"
#include "pushlab/rewards/push_rewards.h"
#include "pushlab/rewards/reward_map.h"
#include "pushlab/rewards/reward_settings.h"
#include "pushlab/rewards/sensitivity.h"
#include "pushlab/rewards/subgrid_bootstrap.h"
#include "pushlab/rewards/subgrid_fit.h"
#include "pushlab/stats/correlation.h"
#include "pushlab/stats/summary.h"
#include "reward_tables.h"

namespace pushlab {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

TEST(Rewards, ThesisSettingsOfMethodsSection2) {
  const RewardSettings p = thesis_reward_settings("pitch");
  EXPECT_EQ(p.pk_ref, (Vec3{40, -20, 0}));
  EXPECT_EQ(p.pk_weights, (Vec3{40, 20, 10}));
  EXPECT_EQ(p.axis, (Vec3{0, -1, 0}));
  EXPECT_EQ(p.w_h, 1);
  EXPECT_EQ(p.w_v, 0.5);
  const RewardSettings y = thesis_reward_settings("yaw");
  EXPECT_EQ(y.pk_ref, (Vec3{20, 10, 0}));
  EXPECT_EQ(y.pk_weights, (Vec3{20, 20, 10}));
  EXPECT_EQ(y.axis, (Vec3{0, 0, -1}));
  EXPECT_EQ(y.w_v, 20);
}

TEST(Rewards, HapticVisualAndCombinedByHand) {
  const RewardSettings s = thesis_reward_settings("pitch");
  // pK = [45, -10, 6]: ((45-40)/40)^2 = 1/64, ((-10+20)/20)^2 = 1/4,
  // (6/10)^2 = 0.36; the sum is 0.625625.
  EXPECT_NEAR(haptic_reward({45, -10, 6}, s), -std::sqrt(0.625625), 1e-15);
  EXPECT_NEAR(haptic_reward({45, -10, 6}, s), -0.7909646, 1e-7);
  EXPECT_EQ(haptic_reward({40, -20, 0}, s), 0.0);  // at pK' exactly
  // R_V = V_r . [0, -1, 0] = 0.05 rad.
  EXPECT_DOUBLE_EQ(visual_reward({0.01, -0.05, 0.002}, s), 0.05);
  PushRow row;
  row.pk1 = 45;
  row.pk2 = -10;
  row.pk4 = 6;
  row.vr = std::array<double, 3>{0.01, -0.05, 0.002};
  const PushRewards r = push_rewards(row, s);
  // R_total = 1 * -0.7909646 + 0.5 * 0.05.
  EXPECT_NEAR(*r.r_total, -0.7909646 + 0.025, 1e-7);
  // Yaw: V_r' = [0, 0, -1]: R_V = -0.002.
  EXPECT_DOUBLE_EQ(
      visual_reward({0.01, -0.05, 0.002}, thesis_reward_settings("yaw")),
      -0.002);
}

TEST(Rewards, MissingFeaturesGiveMissingRewardsNeverZero) {
  const RewardSettings s = thesis_reward_settings("yaw");
  PushRow row;
  row.pk1 = 20;
  row.pk2 = 10;  // pk4 missing
  row.vr = std::array<double, 3>{0, 0, -0.1};
  const PushRewards r = push_rewards(row, s);
  EXPECT_FALSE(r.r_h);
  EXPECT_FALSE(r.r_total);
  ASSERT_TRUE(r.r_v);
  EXPECT_DOUBLE_EQ(*r.r_v, 0.1);
}

TEST(Rewards, SettingsNeedManipulationOrEveryOption) {
  RewardOverrides given;
  given.pk_ref = Vec3{1, 2, 3};
  EXPECT_THROW(resolve_reward_settings(given), SettingError);
  given.pk_weights = Vec3{1, 1, 1};
  given.axis = Vec3{0, 3, 4};
  given.w_h = 1;
  given.w_v = 2;
  const RewardSettings s = resolve_reward_settings(given);
  EXPECT_DOUBLE_EQ(s.axis[1], 0.6);  // normalised
  EXPECT_DOUBLE_EQ(s.axis[2], 0.8);
  given.pk_weights = Vec3{1, 0, 1};
  EXPECT_THROW(resolve_reward_settings(given), SettingError);
  RewardOverrides partial;
  partial.manipulation = "pitch";
  partial.w_v = 3;
  const RewardSettings p = resolve_reward_settings(partial);
  EXPECT_EQ(p.w_v, 3);
  EXPECT_EQ(p.pk_ref, (Vec3{40, -20, 0}));
}

GridValues hand_grid() {
  // Rows are x = 0, 10, 30, 35 (irregular), columns y = -20, 0, 20, 40.
  GridValues g;
  g.x = {0, 10, 30, 35};
  g.y = {-20, 0, 20, 40};
  g.z = {1, 2, 1,    0,  //
         2, 5, 2,    1,  //
         1, 2, kNan, 3,  //
         0, 1, 4,    3};
  return g;
}

TEST(GridMaxima, LocalMaximaOfAHandMadeGrid) {
  const std::vector<GridPoint> m = local_maxima(hand_grid());
  // (10, 0) = 5 beats all 8 neighbours; (35, 20) = 4 beats its 4 present
  // neighbours (the hole at (30, 20) does not count); (30, 40) = 3 ties
  // with (35, 40) and (0, 0) = 2 ties with (10, -20): no maxima.
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[0].x, 10);
  EXPECT_EQ(m[0].y, 0);
  EXPECT_EQ(m[0].value, 5);
  EXPECT_EQ(m[1].x, 35);
  EXPECT_EQ(m[1].y, 20);
  EXPECT_EQ(m[1].value, 4);
  const auto best = global_maximum(hand_grid());
  ASSERT_TRUE(best);
  EXPECT_EQ(best->x, 10);
  EXPECT_EQ(best->y, 0);
}

TEST(GridMaxima, TiesGoToTheFirstCellAndEmptyGridsHaveNone) {
  GridValues g;
  g.x = {0, 1};
  g.y = {0, 1};
  g.z = {kNan, 7, 7, kNan};
  const auto best = global_maximum(g);
  ASSERT_TRUE(best);
  EXPECT_EQ(best->x, 0);
  EXPECT_EQ(best->y, 1);
  // Two equal diagonal neighbours: neither is larger than the other.
  EXPECT_TRUE(local_maxima(g).empty());
  g.z = {kNan, kNan, kNan, kNan};
  EXPECT_FALSE(global_maximum(g));
}

// f = 2 - ((x-33)/20)^2 - ((y+4)/25)^2 + 0.0006 (x-33)(y+4): concave (4ab
// - c^2 = 1.6e-5 - 3.6e-7 > 0) with its vertex at (33, -4), value 2.
double quadratic(double x, double y) {
  const double u = x - 33, v = y + 4;
  return 2 - u * u / 400 - v * v / 625 + 0.0006 * u * v;
}

TEST(SubgridFit, KnownQuadraticGivesItsVertex) {
  GridValues g;
  g.x = {0, 15, 30, 45, 60};
  g.y = {-30, -15, 0, 15};
  for (double x : g.x) {
    for (double y : g.y) g.z.push_back(quadratic(x, y));
  }
  const auto best = global_maximum(g);
  ASSERT_TRUE(best);
  EXPECT_EQ(best->x, 30);  // the cell nearest the vertex
  EXPECT_EQ(best->y, 0);
  const SubgridOptimum s = subgrid_optimum(g, best->i, best->j);
  EXPECT_EQ(s.model, "full");
  EXPECT_EQ(s.cells, 9);
  EXPECT_NEAR(s.x, 33, 1e-9);
  EXPECT_NEAR(s.y, -4, 1e-9);
  EXPECT_NEAR(s.value, 2, 1e-12);
}

TEST(SubgridFit, AtTheBorderOnlyTheOtherAxisIsFitted) {
  // The vertex (40, 15) lies beyond the grid's last x = 30: along x the
  // neighbourhood has 2 values, so only the parabola along y through the
  // best cell is fitted; x stays at the cell's.
  GridValues g;
  g.x = {0, 15, 30};
  g.y = {0, 15, 30};
  for (double x : g.x) {
    for (double y : g.y) {
      g.z.push_back(-(x - 40) * (x - 40) / 100 - (y - 17) * (y - 17) / 50);
    }
  }
  const auto best = global_maximum(g);
  ASSERT_EQ(best->x, 30);
  ASSERT_EQ(best->y, 15);
  const SubgridOptimum s = subgrid_optimum(g, best->i, best->j);
  EXPECT_EQ(s.model, "y_only");
  EXPECT_EQ(s.x, 30);
  EXPECT_NEAR(s.y, 17, 1e-9);
  EXPECT_NEAR(s.value, -1, 1e-9);  // -(30-40)^2/100
}

TEST(SubgridFit, StaysInsideTheNeighbourhood) {
  // Cell values rising towards +x: the fitted surface's maximum is sought
  // over the neighbourhood only, never beyond it.
  GridValues g;
  g.x = {0, 1, 2};
  g.y = {0, 1, 2};
  g.z = {0, 0,   0,  //
         1, 3,   1,  //
         2, 2.9, 2};
  const SubgridOptimum s = subgrid_optimum(g, 1, 1);
  EXPECT_EQ(s.model, "full");
  EXPECT_GE(s.x, 0);
  EXPECT_LE(s.x, 2);
  EXPECT_GE(s.y, 0);
  EXPECT_LE(s.y, 2);
  EXPECT_GT(s.x, 1);  // pulled towards the larger row
}

TEST(SubgridFit, TooSmallANeighbourhoodKeepsTheCell) {
  GridValues g;
  g.x = {0, 15};
  g.y = {0, 15};
  g.z = {1, 2, 3, 4};
  const SubgridOptimum s = subgrid_optimum(g, 1, 1);
  EXPECT_EQ(s.model, "none");
  EXPECT_EQ(s.x, 15);
  EXPECT_EQ(s.y, 15);
  EXPECT_EQ(s.value, 4);
}

TEST(Stats, SummaryMeanAndSampleSd) {
  const Summary s = summarize({2, 4, 9});
  EXPECT_EQ(s.n, 3);
  EXPECT_DOUBLE_EQ(*s.mean, 5);
  // ((2-5)^2 + (4-5)^2 + (9-5)^2) / 2 = 13.
  EXPECT_DOUBLE_EQ(*s.sd, std::sqrt(13.0));
  EXPECT_FALSE(summarize({1}).sd);
  EXPECT_FALSE(summarize({}).mean);
}

TEST(Stats, PearsonAndCovarianceByHandWithMissingPairsLeftOut) {
  // x = 1..4, y = 2, 4, 5, 9: sxy = 11, sxx = 5, syy = 26.
  const std::vector<double> x{1, 2, 3, 4, 7}, y{2, 4, 5, 9, kNan};
  const CorrelationMatrix c = correlation_matrix({x, y});
  EXPECT_EQ(c.pairs(0, 1), 4);
  EXPECT_EQ(c.pairs(0, 0), 5);
  EXPECT_NEAR(c.correlation(0, 1), 11 / std::sqrt(130.0), 1e-15);
  EXPECT_NEAR(c.covariance(0, 1), 11.0 / 3, 1e-15);
  EXPECT_NEAR(c.covariance(1, 1), 26.0 / 3, 1e-15);
  EXPECT_EQ(c.correlation(1, 1), 1.0);
  // A constant column has no correlation.
  const CorrelationMatrix k = correlation_matrix({x, {3, 3, 3, 3, 3}});
  EXPECT_TRUE(std::isnan(k.correlation(0, 1)));
  EXPECT_EQ(k.covariance(0, 1), 0.0);
  const auto line = least_squares_line({1, 2, 3}, {1, 3, 5});
  ASSERT_TRUE(line);
  EXPECT_DOUBLE_EQ(line->slope, 2);
  EXPECT_DOUBLE_EQ(line->intercept, -1);
}

TEST(Surface, MonotoneBicubicThroughTheCellsWithoutOvershoot) {
  std::vector<double> x, y, v;
  for (double a : {0.0, 15.0, 30.0}) {
    for (double b : {0.0, 15.0}) {
      x.push_back(a);
      y.push_back(b);
      v.push_back(a == 15 && b == 0 ? 10.0 : 1.0);  // one sharp peak
    }
  }
  SurfaceLattice l{31, 16, 0, 30, 0, 15};  // every degree
  const Surface s = interpolate_surface(x, y, v, l, 15, 15);
  EXPECT_EQ(s.method, "monotone bicubic");
  EXPECT_NEAR(s.z[0 * 31 + 15], 10.0, 1e-12);  // (15, 0) exactly
  EXPECT_NEAR(s.z[15 * 31 + 30], 1.0, 1e-12);  // (30, 15)
  for (double z : s.z) {
    EXPECT_LE(z, 10.0 + 1e-12);
    EXPECT_GE(z, 1.0 - 1e-12);
  }
}

TEST(Surface, IncompleteGridsUseASplineShownOnlyNearCells) {
  // An L shape: (30, 30) is missing; the far corner is more than a step
  // from any cell and stays blank.
  std::vector<double> x{0, 15, 30, 0, 15, 0, 0}, y{0, 0, 0, 15, 15, 30, 45},
      v{1, 2, 3, 2, 3, 4, 5};
  SurfaceLattice l{31, 46, 0, 30, 0, 45};
  const Surface s = interpolate_surface(x, y, v, l, 15, 15);
  EXPECT_EQ(s.method, "thin-plate spline");
  EXPECT_NEAR(s.z[0 * 31 + 30], 3, 1e-9);  // a cell: interpolated exactly
  EXPECT_NEAR(s.z[15 * 31 + 15], 3, 1e-9);
  EXPECT_TRUE(std::isnan(s.z[45 * 31 + 30]));  // outside the hull
  EXPECT_FALSE(std::isnan(s.z[10 * 31 + 10]));
}

TEST(Sensitivity, FamilyIsEachElementPlusMinus25PercentAndTheMeanPk1) {
  const RewardSettings s = thesis_reward_settings("pitch");
  const auto family = pk_ref_family(s, 38.5);
  ASSERT_EQ(family.size(), 8u);
  EXPECT_EQ(family[0].name, "base");
  EXPECT_EQ(family[1].pk_ref, (Vec3{50, -20, 0}));
  EXPECT_EQ(family[2].pk_ref, (Vec3{30, -20, 0}));
  EXPECT_EQ(family[3].pk_ref, (Vec3{40, -15, 0}));
  EXPECT_EQ(family[4].pk_ref, (Vec3{40, -25, 0}));
  // pk4' = 0: +-25 % of its weight 10.
  EXPECT_EQ(family[5].pk_ref, (Vec3{40, -20, 2.5}));
  EXPECT_EQ(family[6].pk_ref, (Vec3{40, -20, -2.5}));
  EXPECT_EQ(family[7].name, "pk1_mean");
  EXPECT_EQ(family[7].pk_ref, (Vec3{38.5, -20, 0}));
}

// Settings under which R_H = -|pK| and R_V = V_z: pushes with pK = 0 have
// R_H = 0 and R_total = R_V = V_z.
RewardSettings plain_settings() {
  RewardSettings s;
  s.pk_ref = {0, 0, 0};
  s.pk_weights = {1, 1, 1};
  s.axis = {0, 0, 1};
  s.w_h = 1;
  s.w_v = 1;
  return s;
}

PushRow push_at(double theta, double alpha, std::optional<double> vz) {
  PushRow p;
  p.theta_deg = theta;
  p.alpha_deg = alpha;
  p.distance_mm = 4;
  p.pk1 = p.pk2 = p.pk4 = 0.0;
  if (vz) p.vr = std::array<double, 3>{0, 0, *vz};
  return p;
}

TEST(GridMaxima, BorderIsWhereTheGridEndsOrHasNoCell) {
  // 5 x 5 positions, (3, 3) not commanded: (1, 1) has all 8 neighbours,
  // (2, 2) lacks one, every cell of the outer ring lies on the border.
  GridValues g;
  g.x = {0, 1, 2, 3, 4};
  g.y = {0, 1, 2, 3, 4};
  g.z.assign(25, 1.0);
  g.z[3 * 5 + 3] = kNan;
  EXPECT_FALSE(on_grid_border(g, 1, 1));
  EXPECT_TRUE(on_grid_border(g, 2, 2));
  EXPECT_FALSE(on_grid_border(g, 1, 2));
  EXPECT_TRUE(on_grid_border(g, 0, 2));
  EXPECT_TRUE(on_grid_border(g, 4, 4));
  EXPECT_TRUE(on_grid_border(g, 2, 0));
}

// A 4 x 4 grid (theta, alpha = 0..45 by 15) of R_V values with a local
// maximum inside at (15, 15) and the largest value on the border at (45, 45):
//   theta\alpha  0    15   30   45
//   0            0.1  0.2  0.1  0.0
//   15           0.2  0.5  0.2  0.1
//   30           0.1  0.2  0.3  0.4
//   45           0.0  0.1  0.4  0.8
// (30, 45) = 0.4 ties with (45, 30): neither is a maximum.
const double kBorderGrid[4][4] = {{0.1, 0.2, 0.1, 0.0},
                                  {0.2, 0.5, 0.2, 0.1},
                                  {0.1, 0.2, 0.3, 0.4},
                                  {0.0, 0.1, 0.4, 0.8}};

TEST(RewardMap, LocalMaximaOnTheBorderAreMarked) {
  std::vector<PushRow> pushes;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j)
      pushes.push_back(push_at(15.0 * i, 15.0 * j, kBorderGrid[i][j]));
  }
  const RewardMap m = compute_reward_map(pushes, plain_settings(), 4);
  for (RewardKind kind : {RewardKind::kVisual, RewardKind::kCombined}) {
    const RewardOptimum& o = m.optimum[index_of(kind)];
    ASSERT_EQ(o.local_maxima.size(), 2u);
    EXPECT_EQ(o.local_maxima[0].x, 15);
    EXPECT_EQ(o.local_maxima[0].y, 15);
    EXPECT_FALSE(o.local_maxima[0].on_border);
    EXPECT_EQ(o.local_maxima[1].x, 45);
    EXPECT_EQ(o.local_maxima[1].y, 45);
    EXPECT_TRUE(o.local_maxima[1].on_border);
    ASSERT_TRUE(o.grid);
    EXPECT_EQ(o.grid->x, 45);
    EXPECT_TRUE(o.grid->on_border);
  }
}

TEST(RewardMap, CellWithoutCombinedRewardIsAbsentFromItsGrid) {
  // 3 x 3 cells; the centre (15, 15) has R_H (its pK) but no V_r, so no
  // R_V and no R_total, although its R_H is the largest.
  std::vector<PushRow> pushes;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const bool centre = i == 1 && j == 1;
      PushRow p =
          push_at(15.0 * i, 15.0 * j,
                  centre ? std::nullopt : std::optional<double>(0.1 * (i + j)));
      p.pk1 = centre ? 0.0 : 1.0;  // R_H = 0 at the centre, -1 elsewhere
      pushes.push_back(p);
    }
  }
  const RewardMap m = compute_reward_map(pushes, plain_settings(), 4);
  const GridValues total = m.values(RewardKind::kCombined);
  EXPECT_FALSE(total.has(1, 1));
  EXPECT_TRUE(m.values(RewardKind::kHaptic).has(1, 1));
  EXPECT_TRUE(m.commanded().has(1, 1));  // a cell of the grid all the same
  EXPECT_EQ(m.cells[4].n, 1);
  EXPECT_EQ(m.cells[4].reward[index_of(RewardKind::kCombined)].n, 0);
  EXPECT_FALSE(m.cells[4].reward[index_of(RewardKind::kCombined)].mean);
  // R_total = -1 + 0.1 (i + j): best at (30, 30) = -0.6; the centre is
  // never a maximum of R_total, and is R_H's best.
  const RewardOptimum& c = m.optimum[index_of(RewardKind::kCombined)];
  EXPECT_EQ(c.grid->x, 30);
  EXPECT_EQ(c.grid->y, 30);
  EXPECT_NEAR(c.grid->value, -0.6, 1e-12);
  for (const GridPoint& p : c.local_maxima) EXPECT_FALSE(p.i == 1 && p.j == 1);
  EXPECT_EQ(m.optimum[index_of(RewardKind::kHaptic)].grid->x, 15);
}

TEST(Surface, CellsWithoutAValueAreBlankNeverInterpolatedOver) {
  // A 3 x 3 grid (x = 0, 10, 30; y = 0, 10, 20) without (10, 10): the
  // spline through the other 8 would cover it; its box [5, 20] x [5, 15]
  // (half-way to the neighbours) is blanked.
  const std::vector<double> xe = cell_edges({0, 10, 30}, 10);
  EXPECT_EQ(xe, (std::vector<double>{-5, 5, 20, 35}));
  const std::vector<double> ye = cell_edges({0, 10, 20}, 10);
  std::vector<double> x, y, v;
  for (double a : {0.0, 10.0, 30.0}) {
    for (double b : {0.0, 10.0, 20.0}) {
      if (a == 10 && b == 10) continue;
      x.push_back(a);
      y.push_back(b);
      v.push_back(a + 2 * b);
    }
  }
  SurfaceLattice l{36, 21, 0, 35, 0, 20};  // every unit
  Surface s = interpolate_surface(x, y, v, l, 10, 10);
  EXPECT_FALSE(std::isnan(s.z[10 * 36 + 10]));  // covered before blanking
  blank_boxes(s, l, {{xe[1], xe[2], ye[1], ye[2]}});
  for (int j = 0; j < l.ny; ++j) {
    for (int i = 0; i < l.nx; ++i) {
      const bool inside = i >= 5 && i <= 20 && j >= 5 && j <= 15;
      if (inside) {
        EXPECT_TRUE(std::isnan(s.z[j * 36 + i])) << i << "," << j;
      }
    }
  }
  EXPECT_NEAR(s.z[0 * 36 + 10], 10, 1e-9);      // (10, 0): a cell, exactly
  EXPECT_NEAR(s.z[10 * 36 + 30], 50, 1e-9);     // (30, 10)
  EXPECT_FALSE(std::isnan(s.z[10 * 36 + 4]));   // (4, 10): outside the box
  EXPECT_FALSE(std::isnan(s.z[16 * 36 + 10]));  // (10, 16)
}

std::vector<PushRow> paraboloid_rows(int repeats, uint64_t seed) {
  std::vector<PushRow> rows;
  for (const auto& p : test::paraboloid_pushes(repeats, seed))
    rows.push_back(push_at(p.theta_deg, p.alpha_deg, p.vz));
  return rows;
}

TEST(SubgridBootstrap, IntervalHoldsTheTrueVertexAndShrinksWithRepeats) {
  // Over 20 tables each of 3 and of 12 repeats: the 95 % intervals hold the
  // vertex in 17 to 20 of them per axis (over 200 tables in 90 to 94 %:
  // percentile intervals from a few pushes a cell run a little short), at
  // least 16 asked; 4 times the repeats halve their width (sd / sqrt(n)),
  // on average to at most 0.7 of it.
  int held[2][2] = {}, tables = 20;
  double width[2][2] = {};
  for (int seed = 1; seed <= tables; ++seed) {
    for (int k = 0; k < 2; ++k) {
      RewardMap m = compute_reward_map(paraboloid_rows(k == 0 ? 3 : 12, seed),
                                       plain_settings(), 4);
      add_subgrid_bootstrap(m, 400, kSubgridSeed);
      const SubgridOptimum& s =
          m.optimum[index_of(RewardKind::kVisual)].subgrid;
      ASSERT_EQ(s.model, "full");
      ASSERT_TRUE(s.spread && s.spread->x && s.spread->y) << seed;
      EXPECT_TRUE(s.spread->reason.empty());
      EXPECT_EQ(s.spread->resamples, 400);
      const AxisSpread& tx = *s.spread->x;
      const AxisSpread& ty = *s.spread->y;
      EXPECT_LT(tx.ci_low, s.x + 1e-9);
      EXPECT_GT(tx.ci_high, s.x - 1e-9);
      EXPECT_GT(tx.sd, 0);
      held[k][0] += tx.ci_low <= test::kParaboloidTheta &&
                    test::kParaboloidTheta <= tx.ci_high;
      held[k][1] += ty.ci_low <= test::kParaboloidAlpha &&
                    test::kParaboloidAlpha <= ty.ci_high;
      width[k][0] += (tx.ci_high - tx.ci_low) / tables;
      width[k][1] += (ty.ci_high - ty.ci_low) / tables;
    }
  }
  for (int k = 0; k < 2; ++k) {
    EXPECT_GE(held[k][0], 16) << k;
    EXPECT_GE(held[k][1], 16) << k;
  }
  EXPECT_LT(width[1][0], 0.7 * width[0][0]);
  EXPECT_LT(width[1][1], 0.7 * width[0][1]);
  EXPECT_GT(width[1][0], 0.3 * width[0][0]);  // and not to nothing
}

TEST(SubgridBootstrap, SameSeedSameIntervalsAndNoneFromSinglePushes) {
  RewardMap a = compute_reward_map(paraboloid_rows(4, 7), plain_settings(), 4);
  RewardMap b = a, c = a;
  add_subgrid_bootstrap(a, 200, 11);
  add_subgrid_bootstrap(b, 200, 11);
  add_subgrid_bootstrap(c, 200, 12);
  const auto& sa = *a.optimum[index_of(RewardKind::kVisual)].subgrid.spread;
  const auto& sb = *b.optimum[index_of(RewardKind::kVisual)].subgrid.spread;
  const auto& sc = *c.optimum[index_of(RewardKind::kVisual)].subgrid.spread;
  EXPECT_EQ(sa.x->ci_low, sb.x->ci_low);
  EXPECT_EQ(sa.y->ci_high, sb.y->ci_high);
  EXPECT_EQ(sa.x->sd, sb.x->sd);
  EXPECT_NE(sa.x->sd, sc.x->sd);
  // One push per cell: resampling a cell cannot move its mean.
  RewardMap one =
      compute_reward_map(paraboloid_rows(1, 7), plain_settings(), 4);
  add_subgrid_bootstrap(one, 200, 11);
  const auto& s1 = *one.optimum[index_of(RewardKind::kVisual)].subgrid.spread;
  EXPECT_FALSE(s1.x);
  EXPECT_FALSE(s1.y);
  EXPECT_NE(s1.reason.find("single push"), std::string::npos);
  // A 2 x 2 grid: no sub-grid fit, no interval.
  RewardMap small = compute_reward_map(
      {push_at(0, 0, 0.1), push_at(0, 0, 0.2), push_at(0, 15, 0.3),
       push_at(0, 15, 0.4), push_at(15, 0, 0.1), push_at(15, 0, 0.1),
       push_at(15, 15, 0.0), push_at(15, 15, 0.1)},
      plain_settings(), 4);
  add_subgrid_bootstrap(small, 200, 11);
  const auto& s2 = *small.optimum[index_of(RewardKind::kVisual)].subgrid.spread;
  EXPECT_FALSE(s2.x);
  EXPECT_NE(s2.reason.find("no sub-grid fit"), std::string::npos);
}

}  // namespace
}  // namespace pushlab
