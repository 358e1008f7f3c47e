#pragma once

#include <optional>
#include <string>
#include <vector>

#include "pushlab/models/law_fit.h"

namespace pushlab {

// A straight-line law y = slope x + intercept (the distance and stiffness
// laws, section 4.4 / 4.6.2) by ordinary least squares. NaN marks a
// missing value; such points are left out (`left_out` counts them).
struct LineLaw {
  LawFit fit;  // params: slope, intercept
  long left_out = 0;
};

// Throws std::invalid_argument with a message naming the
// problem (one distinct x, fewer than 3 points): the caller says which
// file and law.
LineLaw fit_line_law(const std::vector<double>& x,
                     const std::vector<double>& y);

// Means of y per distinct x (missing y left out), for fits over means as
// the thesis draws them; x ascending.
struct GroupMeans {
  std::vector<double> x, mean;
  std::vector<long> n;
};
GroupMeans means_by_x(const std::vector<double>& x,
                      const std::vector<double>& y);

// The fitted mean and half-width of its 95 % confidence band at x0.
struct BandPoint {
  double mean = 0, half_width = 0;
};
BandPoint line_band(const LawFit& fit, double x0);

// y ~ beta . [columns..., 1] by least squares (the haptic map Tr_H); rows
// with any NaN are left out. params are named `names` then "intercept".
struct LinearMap {
  LawFit fit;
  long left_out = 0;
  std::vector<double> fitted;  // per used row
};
LinearMap fit_linear_map(const std::vector<std::vector<double>>& columns,
                         const std::vector<std::string>& names,
                         const std::vector<double>& y);

}  // namespace pushlab
