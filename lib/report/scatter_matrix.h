#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace pushlab {

// A matrix of pairwise scatter plots (the thesis's covariance diagrams,
// Figs. 4.15, 4.28, 4.29): below the diagonal each pair's points with its
// Pearson r, on the diagonal each variable's histogram, above it r on a tile
// coloured by r. Pairs with |r| >= highlight get a red frame and, in the
// scatter, their least-squares line; pairs whose relation holds by
// construction are never highlighted but drawn grey, hatched and marked
// "by construction".
struct ScatterMatrix {
  std::string title, subtitle;
  std::vector<std::string> labels;           // with units
  std::vector<std::vector<double>> columns;  // NaN: missing (left out)
  double highlight = 0.8;
  // Column index pairs (either order) related by construction, e.g. a sum
  // and its terms: their r is no finding.
  std::vector<std::pair<size_t, size_t>> by_construction;
  int size_px = 1800;
};

// Writes the figure; r is computed over each pair's complete rows.
void plot_scatter_matrix(const std::string& png_path, const ScatterMatrix& m);

}  // namespace pushlab
