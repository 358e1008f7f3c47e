#pragma once

#include <cstdint>
#include <functional>
#include <vector>

namespace pushlab {

// Case-resampling bootstrap (--bootstrap N): refit on N resamples of the
// points drawn with replacement; standard error = sd of the replicates,
// 95 % interval = their 2.5 and 97.5 percentiles. A fixed seed and
// std::mt19937_64 (fully specified by the standard) make it the same on
// every run and platform.
struct BootstrapInterval {
  double se = 0, ci_low = 0, ci_high = 0;
};
struct BootstrapResult {
  std::vector<BootstrapInterval> params;
  long resamples = 0;  // asked for
  long failed = 0;     // degenerate resamples (e.g. one distinct x), skipped
  std::uint64_t seed = 0;
};

// `refit` maps the resampled point indices to the parameter values, and
// throws std::invalid_argument for a resample it cannot fit.
using Refit = std::function<std::vector<double>(const std::vector<size_t>&)>;
BootstrapResult case_bootstrap(size_t points, long resamples,
                               std::uint64_t seed, const Refit& refit);

}  // namespace pushlab
