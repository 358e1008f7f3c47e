#pragma once

#include <string>

#include "pushlab/rewards/grid_maxima.h"

namespace pushlab {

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
  int cells = 0;  // neighbourhood cells the fit used
};

SubgridOptimum subgrid_optimum(const GridValues& grid, size_t i, size_t j);

}  // namespace pushlab
