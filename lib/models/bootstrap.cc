#include "pushlab/models/bootstrap.h"

#include <random>
#include <stdexcept>

#include "pushlab/stats/resampling.h"
#include "pushlab/stats/summary.h"

namespace pushlab {

BootstrapResult case_bootstrap(size_t points, long resamples,
                               std::uint64_t seed, const Refit& refit) {
  BootstrapResult out;
  out.resamples = resamples;
  out.seed = seed;
  std::mt19937_64 rng(seed);
  std::vector<std::vector<double>> replicates;  // per parameter
  std::vector<size_t> pick(points);
  for (long b = 0; b < resamples; ++b) {
    for (size_t& i : pick) i = uniform_index(rng, points);
    std::vector<double> values;
    try {
      values = refit(pick);
    } catch (const std::invalid_argument&) {
      ++out.failed;
      continue;
    }
    replicates.resize(values.size());
    for (size_t k = 0; k < values.size(); ++k)
      replicates[k].push_back(values[k]);
  }
  for (const std::vector<double>& r : replicates) {
    BootstrapInterval interval;
    interval.se = summarize(r).sd.value_or(0.0);
    interval.ci_low = percentile(r, 0.025);
    interval.ci_high = percentile(r, 0.975);
    out.params.push_back(interval);
  }
  return out;
}

}  // namespace pushlab
