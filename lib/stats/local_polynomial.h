#pragma once

#include <vector>

namespace pushlab {

// Tricube kernel (1 - |u|^3)^3 on |u| < 1, else 0.
double tricube(double u);

// Weights of the weighted local polynomial fit of `degree` at dt = 0 (the
// smoother's row of the hat matrix): estimate = sum_j l_j y_j for samples
// y_j at offsets dt_j with weights w_j. Empty when under-determined.
std::vector<double> local_fit_row(const std::vector<double>& dt,
                                  const std::vector<double>& w, int degree);

// Covariance of two local-polynomial estimates lag frames apart on an even
// grid of unit spacing (tricube support half_window_frames), per unit
// variance of independent measurements: sum_j l_j m_j of their rows l and m.
// result[k] for lags k = 0..max_lag; result[0] = sum_j l_j^2, the inverse of
// the fit's effective number of measurements; 0 once the supports no longer
// overlap.
std::vector<double> local_fit_autocovariance(double half_window_frames,
                                             int degree, int max_lag);

}  // namespace pushlab
