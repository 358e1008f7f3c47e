#pragma once

#include <string>
#include <vector>

namespace pushlab {

// Where a surface is evaluated: nx x ny points from (x0, y0) to (x1, y1),
// both ends included.
struct SurfaceLattice {
  int nx = 0, ny = 0;
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  double x_at(int i) const {
    return nx > 1 ? x0 + (x1 - x0) * i / (nx - 1) : x0;
  }
  double y_at(int j) const {
    return ny > 1 ? y0 + (y1 - y0) * j / (ny - 1) : y0;
  }
};

struct Surface {
  std::vector<double> z;  // z[j * nx + i]; NaN where nothing is shown
  std::string method;     // "monotone bicubic", "thin-plate spline" or
                          // "nearest cell"
};

// A smooth surface through values at points, for display (e.g. a heat map
// over a grid of cells); it interpolates the values exactly and is never
// extrapolated.
// - A complete rectilinear grid (every x with every y, >= 2 of each): the
//   tensor product of monotone piecewise cubics (Fritsch-Carlson), which
//   does not overshoot, so the surface's bumps are where the data's are.
// - Other point sets: a thin-plate spline in coordinates scaled by each
//   axis' step (so both axes weigh alike), shown only inside the convex
//   hull of the points and within one step of a point.
// - Points on one line, fewer than 3, or too many for a dense solve: tiles,
//   each point's value within half a step of it.
Surface interpolate_surface(const std::vector<double>& x,
                            const std::vector<double>& y,
                            const std::vector<double>& value,
                            const SurfaceLattice& lattice, double x_step,
                            double y_step);

// An axis-aligned box of the plane: the cell of one grid position.
struct CellBox {
  double x0 = 0, x1 = 0, y0 = 0, y1 = 0;
};

// The edges of the cells around sorted grid positions `centres`: half-way
// between neighbours, and half a `step` beyond the first and the last (n + 1
// edges for n positions).
std::vector<double> cell_edges(const std::vector<double>& centres, double step);

// Blanks (NaN) the surface at every lattice point inside a box, its edges
// included: cells that have no value, which a surface must never be
// interpolated over.
void blank_boxes(Surface& surface, const SurfaceLattice& lattice,
                 const std::vector<CellBox>& boxes);

}  // namespace pushlab
