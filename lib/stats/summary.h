#pragma once

#include <optional>
#include <vector>

namespace pushlab {

// Mean, sample standard deviation and count of a set of values.
struct Summary {
  long n = 0;
  std::optional<double> mean;  // none for n = 0
  std::optional<double> sd;    // sample sd (n - 1); none for n < 2
};

// Two passes (mean, then squared deviations) in the given order, so the same
// values in the same order always give the same bits.
Summary summarize(const std::vector<double>& values);

}  // namespace pushlab
