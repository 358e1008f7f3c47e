#pragma once

#include <cstddef>
#include <optional>
#include <vector>

namespace pushlab {

// Values on a rectilinear lattice x[i] x y[j] (sorted, distinct), NaN where
// the lattice has no value: irregular steps and incomplete grids keep only
// the cells that exist, and neighbours are the adjacent lattice positions.
struct GridValues {
  std::vector<double> x, y;
  std::vector<double> z;  // z[i * y.size() + j]

  double at(size_t i, size_t j) const { return z[i * y.size() + j]; }
  bool has(size_t i, size_t j) const;
};

struct GridPoint {
  size_t i = 0, j = 0;
  double x = 0, y = 0, value = 0;
  // Set by mark_border: a maximum here may be one only because the grid
  // ends.
  bool on_border = false;
};

// Cells larger than every one of their (up to 8) neighbours present
// (docs/methods.md section 2); a tie with a neighbour is no maximum. In x, then
// y order.
std::vector<GridPoint> local_maxima(const GridValues& grid);

// The largest value; ties go to the first in x, then y order. None for an
// empty grid.
std::optional<GridPoint> global_maximum(const GridValues& grid);

// Whether cell (i, j) of the grid `cells` (the positions that hold a value,
// e.g. every commanded direction) lies on its border: one of its 8
// neighbouring positions is outside the lattice or not a cell of the grid.
bool on_grid_border(const GridValues& cells, size_t i, size_t j);
// Sets on_border of each point from `cells`.
void mark_border(std::vector<GridPoint>& points, const GridValues& cells);

}  // namespace pushlab
