#pragma once

namespace pushlab {

// The standard normal CDF and its density, tabulated on [-6, 6] and
// interpolated by cubic Hermite splines on the exact values and slopes
// (error < 1e-9): the photometric refinement evaluates them a few million
// times per second, where std::erf and std::exp were half the run time.
// Beyond the table the CDF is 0 or 1 and the density 0.
double normal_cdf(double z, double* pdf);

// The table itself, for inner loops that inline the interpolation (a call
// per evaluation was a tenth of the refinement's time).
struct NormalCdfTable {
  static constexpr double kRange = 6;
  static constexpr int kPerUnit = 64;
  static constexpr int kNodes = static_cast<int>(2 * kRange * kPerUnit) + 1;
  double cdf[kNodes];
  double pdf[kNodes];  // times the node spacing: the spline's end slopes
};
const NormalCdfTable& normal_cdf_table();

// normal_cdf(z, pdf) without the call.
inline double normal_cdf(const NormalCdfTable& t, double z, double* pdf) {
  if (!(z > -NormalCdfTable::kRange)) {
    *pdf = 0;
    return 0;
  }
  if (!(z < NormalCdfTable::kRange)) {
    *pdf = 0;
    return 1;
  }
  const double x = (z + NormalCdfTable::kRange) * NormalCdfTable::kPerUnit;
  const int k = static_cast<int>(x);
  const double s = x - k;
  const double p0 = t.cdf[k], p1 = t.cdf[k + 1];
  const double m0 = t.pdf[k], m1 = t.pdf[k + 1];
  // Hermite basis on s in [0, 1]; the density is the spline's slope.
  const double s2 = s * s, s3 = s2 * s;
  *pdf = ((6 * s2 - 6 * s) * p0 + (3 * s2 - 4 * s + 1) * m0 +
          (6 * s - 6 * s2) * p1 + (3 * s2 - 2 * s) * m1) *
         NormalCdfTable::kPerUnit;
  return (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * m0 +
         (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * m1;
}

// The CDF alone (residuals without Jacobians).
inline double normal_cdf(const NormalCdfTable& t, double z) {
  if (!(z > -NormalCdfTable::kRange)) return 0;
  if (!(z < NormalCdfTable::kRange)) return 1;
  const double x = (z + NormalCdfTable::kRange) * NormalCdfTable::kPerUnit;
  const int k = static_cast<int>(x);
  const double s = x - k;
  const double s2 = s * s, s3 = s2 * s;
  return (2 * s3 - 3 * s2 + 1) * t.cdf[k] + (s3 - 2 * s2 + s) * t.pdf[k] +
         (-2 * s3 + 3 * s2) * t.cdf[k + 1] + (s3 - s2) * t.pdf[k + 1];
}

}  // namespace pushlab
