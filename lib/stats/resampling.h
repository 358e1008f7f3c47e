#pragma once

#include <algorithm>
#include <cstddef>
#include <random>
#include <vector>

namespace pushlab {

// A uniform index in [0, n) from the top 53 bits of one draw: no
// implementation-defined distribution, so std::mt19937_64 (fully specified by
// the standard) gives the same resamples on every platform. Inline:
// bootstraps draw millions.
inline size_t uniform_index(std::mt19937_64& rng, size_t n) {
  // x * 2^-53 is exact: the same as std::ldexp(x, -53).
  return std::min(n - 1, static_cast<size_t>(static_cast<double>(rng() >> 11) *
                                             0x1p-53 * static_cast<double>(n)));
}

// The q-quantile (q in [0, 1]) of `values` by linear interpolation between
// order statistics (numpy's default); `values` must not be empty.
double percentile(std::vector<double> values, double q);

}  // namespace pushlab
