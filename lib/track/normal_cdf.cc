#include "pushlab/track/normal_cdf.h"

#include <cmath>

namespace pushlab {
namespace {

NormalCdfTable make_table() {
  NormalCdfTable t{};
  const double h = 1.0 / NormalCdfTable::kPerUnit;
  for (int k = 0; k < NormalCdfTable::kNodes; ++k) {
    const double z = -NormalCdfTable::kRange + static_cast<double>(k) * h;
    t.cdf[k] = 0.5 * std::erfc(-z * M_SQRT1_2);
    t.pdf[k] = std::exp(-0.5 * z * z) * 0.3989422804014327 * h;
  }
  return t;
}

}  // namespace

const NormalCdfTable& normal_cdf_table() {
  static const NormalCdfTable t = make_table();
  return t;
}

double normal_cdf(double z, double* pdf) {
  return normal_cdf(normal_cdf_table(), z, pdf);
}

}  // namespace pushlab
