#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "pushlab/rewards/grid_maxima.h"

namespace pushlab {

// The spread of one coordinate of a sub-grid optimum over bootstrap
// resamples: their sd and 95 % interval (2.5 and 97.5 percentiles).
struct AxisSpread {
  double sd = 0, ci_low = 0, ci_high = 0;
};

// The uncertainty of a sub-grid optimum (add_subgrid_bootstrap,
// docs/methods.md section 2).
struct SubgridSpread {
  long resamples = 0;
  std::uint64_t seed = 0;
  // None for an axis the fit does not estimate (model x_only, y_only or
  // none), or when no interval can be given (`reason`).
  std::optional<AxisSpread> x, y;
  // Fraction of the resamples whose best cell is the map's.
  double same_cell = 0;
  // Why there is no interval, in a short phrase; empty when there is one.
  std::string reason;
};

// A sub-grid estimate of the best direction (docs/methods.md section 2): a
// quadratic q(x, y) = c0 + c1 x + c2 y + c3 x^2 + c4 xy + c5 y^2 fitted by
// least squares to the cell values of the 3x3 neighbourhood of a cell, and
// the maximum of q over that neighbourhood's box (the vertex when it lies
// inside and q is concave; else a point on the box's edge: "clamped").
struct SubgridOptimum {
  double x = 0, y = 0, value = 0;
  // Which quadratic the neighbourhood supported: "full" (6 terms),
  // "no_cross" (no xy term: too few cells for it), "x_only"/"y_only" (a
  // parabola along one axis through the cell: fewer than 3 distinct values
  // along the other, e.g. at the grid's border or in a one-row grid), or
  // "none" (the cell itself).
  std::string model = "none";
  int cells = 0;                        // neighbourhood cells the fit used
  std::optional<SubgridSpread> spread;  // set by add_subgrid_bootstrap
};

SubgridOptimum subgrid_optimum(const GridValues& grid, size_t i, size_t j);

}  // namespace pushlab
