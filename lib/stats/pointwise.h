#pragma once

#include <optional>
#include <vector>

namespace pushlab {

// Curves on one time grid, value k of every curve at the same instant; an
// empty value is missing there.
using GridCurve = std::vector<std::optional<double>>;

// At each instant, over the curves that have a value there: how many, their
// mean, sample sd (none below two) and median. The mean curve of a
// direction's repeats with its +-1 sd band (Figs. 4.11-4.14), and the
// expected course of a push from its repeats.
struct PointwiseSummary {
  std::vector<long> n;
  GridCurve mean, sd, median;
};
// Every curve must have the same length.
PointwiseSummary summarize_pointwise(const std::vector<GridCurve>& curves);

// The median of the values within +-half_width instants of each instant
// (missing values skipped; missing where the instant itself is). Follows
// monotone stretches exactly and removes excursions shorter than half_width
// instants: a smooth course under a short disturbance.
GridCurve running_median(const GridCurve& curve, int half_width);

// A smooth course through a curve that ignores short excursions from it:
// LOWESS (Cleveland 1979) with local quadratics over +-half_width instants
// (tricube weights) and `iterations` bisquare re-weightings by 6 x the
// median absolute residual. Unlike a running median it follows peaks.
// Missing where the curve is.
GridCurve robust_local_fit(const GridCurve& curve, int half_width,
                           int iterations = 4);

}  // namespace pushlab
