#include "pushlab/rewards/grid_maxima.h"

#include <cmath>

namespace pushlab {

bool GridValues::has(size_t i, size_t j) const {
  return i < x.size() && j < y.size() && !std::isnan(at(i, j));
}

bool on_grid_border(const GridValues& cells, size_t i, size_t j) {
  for (int di = -1; di <= 1; ++di) {
    for (int dj = -1; dj <= 1; ++dj) {
      // Wraps to a huge index below 0, which has() rejects.
      if ((di != 0 || dj != 0) && !cells.has(i + di, j + dj)) return true;
    }
  }
  return false;
}

void mark_border(std::vector<GridPoint>& points, const GridValues& cells) {
  for (GridPoint& p : points) p.on_border = on_grid_border(cells, p.i, p.j);
}

std::vector<GridPoint> local_maxima(const GridValues& g) {
  std::vector<GridPoint> maxima;
  for (size_t i = 0; i < g.x.size(); ++i) {
    for (size_t j = 0; j < g.y.size(); ++j) {
      if (!g.has(i, j)) continue;
      const double v = g.at(i, j);
      bool larger = true;
      for (int di = -1; di <= 1 && larger; ++di) {
        for (int dj = -1; dj <= 1 && larger; ++dj) {
          if (di == 0 && dj == 0) continue;
          // Wraps to a huge index below 0, which has() rejects.
          const size_t ni = i + di, nj = j + dj;
          if (g.has(ni, nj) && !(v > g.at(ni, nj))) larger = false;
        }
      }
      if (larger) maxima.push_back({i, j, g.x[i], g.y[j], v});
    }
  }
  return maxima;
}

std::optional<GridPoint> global_maximum(const GridValues& g) {
  std::optional<GridPoint> best;
  for (size_t i = 0; i < g.x.size(); ++i) {
    for (size_t j = 0; j < g.y.size(); ++j) {
      if (!g.has(i, j)) continue;
      if (!best || g.at(i, j) > best->value) {
        best = GridPoint{i, j, g.x[i], g.y[j], g.at(i, j)};
      }
    }
  }
  return best;
}

}  // namespace pushlab
