#include "track/normal_cdf.h"

#include <array>
#include <cmath>

namespace pushlab {
namespace {

constexpr double kRange = 6;
constexpr int kPerUnit = 64;
constexpr int kNodes = static_cast<int>(2 * kRange * kPerUnit) + 1;

struct Table {
  std::array<double, kNodes> cdf{}, pdf{};
  Table() {
    for (int k = 0; k < kNodes; ++k) {
      const double z = -kRange + static_cast<double>(k) / kPerUnit;
      cdf[k] = 0.5 * std::erfc(-z * M_SQRT1_2);
      pdf[k] = std::exp(-0.5 * z * z) * 0.3989422804014327;
    }
  }
};

const Table& table() {
  static const Table t;
  return t;
}

}  // namespace

double normal_cdf(double z, double* pdf) {
  if (!(z > -kRange)) {
    *pdf = 0;
    return 0;
  }
  if (!(z < kRange)) {
    *pdf = 0;
    return 1;
  }
  const Table& t = table();
  const double x = (z + kRange) * kPerUnit;
  const int k = static_cast<int>(x);
  const double s = x - k, h = 1.0 / kPerUnit;
  const double p0 = t.cdf[k], p1 = t.cdf[k + 1];
  const double m0 = t.pdf[k] * h, m1 = t.pdf[k + 1] * h;
  // Hermite basis on s in [0, 1]; the density is the spline's slope.
  const double s2 = s * s, s3 = s2 * s;
  *pdf = ((6 * s2 - 6 * s) * p0 + (3 * s2 - 4 * s + 1) * m0 +
          (6 * s - 6 * s2) * p1 + (3 * s2 - 2 * s) * m1) *
         kPerUnit;
  return (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * m0 +
         (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * m1;
}

}  // namespace pushlab
