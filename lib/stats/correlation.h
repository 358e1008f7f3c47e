#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

namespace pushlab {

// Pearson correlation and sample covariance between columns of one table,
// each pair over the rows where both values are present (pairwise complete):
// NaN marks a missing value, which is never taken as zero.
struct CorrelationMatrix {
  Eigen::MatrixXd covariance;   // NaN where fewer than 2 pairs
  Eigen::MatrixXd correlation;  // NaN where undefined (< 2 pairs, or a
                                // column constant over the pairs)
  Eigen::MatrixXi pairs;        // rows used for each entry
};

// All columns must have the same length.
CorrelationMatrix correlation_matrix(
    const std::vector<std::vector<double>>& columns);

// Ordinary least-squares line y = slope x + intercept over the
// pairwise-complete rows; none for fewer than 2 rows or a constant x.
struct Line {
  double slope = 0;
  double intercept = 0;
};
std::optional<Line> least_squares_line(const std::vector<double>& x,
                                       const std::vector<double>& y);

}  // namespace pushlab
