#pragma once

#include <string>
#include <vector>

#include "pushlab/models/law_fit.h"

namespace pushlab {

// Loss of a nonlinear fit: l2, or Huber / Cauchy against slips (outliers).
enum class FitLoss { kL2, kHuber, kCauchy };
const char* loss_name(FitLoss loss);

struct DirectionOptions {
  FitLoss loss = FitLoss::kL2;
  bool offset = false;  // delta = A cos(alpha - phi) + c
};

// The direction law delta(alpha) = A cos(alpha - phi) [+ c] (Eqs. 3.49,
// 3.52; section 4.6.1) at fixed theta and P_l. Ceres solves it from the
// closed-form linear solution in (cos alpha, sin alpha); the covariance is
// ceres::Covariance of the (for robust losses IRLS-weighted) residuals,
// scaled by the residual variance, with t_{n-p} intervals. params:
// amplitude (deg, >= 0), phase_deg (in (-180, 180]), [offset (deg)].
struct DirectionFit {
  LawFit fit;
  double loss_scale = 0;  // Huber/Cauchy scale a (deg); 0 for l2
  long left_out = 0;      // pushes without delta
};

// alpha in degrees, delta in degrees, NaN = missing. Throws
// std::invalid_argument naming the problem (too few pushes or distinct
// angles for the parameters, a covariance Ceres cannot compute).
DirectionFit fit_direction(const std::vector<double>& alpha_deg,
                           const std::vector<double>& delta_deg,
                           const DirectionOptions& options);

// The law at alpha (deg) for a fit's parameters.
double direction_law(const LawFit& fit, double alpha_deg);
// Half-width of the 95 % confidence band of the fitted mean at alpha (delta
// method through the parameters' covariance).
double direction_band(const LawFit& fit, double alpha_deg);

}  // namespace pushlab
