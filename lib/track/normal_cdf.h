#pragma once

namespace pushlab {

// The standard normal CDF and its density, tabulated on [-6, 6] and
// interpolated by cubic Hermite splines on the exact values and slopes
// (error < 1e-9): the photometric refinement evaluates them a few million
// times per second, where std::erf and std::exp were half the run time.
// Beyond the table the CDF is 0 or 1 and the density 0.
double normal_cdf(double z, double* pdf);

}  // namespace pushlab
