#include "pushlab/stats/acquisition.h"

#include <algorithm>
#include <cmath>

namespace pushlab {

double normal_pdf(double z) {
  constexpr double kInvSqrt2Pi = 0.39894228040143267794;
  return kInvSqrt2Pi * std::exp(-0.5 * z * z);
}

double normal_cdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

double expected_improvement(double mean, double sd, double incumbent,
                            double xi) {
  const double gain = mean - incumbent - xi;
  if (!(sd > 0)) return std::max(0.0, gain);
  const double z = gain / sd;
  return gain * normal_cdf(z) + sd * normal_pdf(z);
}

double augmented_expected_improvement(double mean, double sd, double incumbent,
                                      double xi, double noise_sd) {
  const double ei = expected_improvement(mean, sd, incumbent, xi);
  if (!(noise_sd > 0)) return ei;
  return ei * (1 - noise_sd / std::sqrt(sd * sd + noise_sd * noise_sd));
}

double upper_confidence_bound(double mean, double sd, double kappa) {
  return mean + kappa * sd;
}

}  // namespace pushlab
