#pragma once

#include <optional>
#include <string>
#include <vector>

#include "pushlab/io/push_table_reader.h"

namespace pushlab {

// Repeatability of the push features over the repeats of one commanded push
// (section 4.3, docs/methods.md section 7).

// The features whose spread is summarised, in output order, each with the
// magnitude below which its mean counts as ~0 (no CV): the extraction's own
// resolution, the tolerances of `pushlab check`.
struct RepeatabilityFeature {
  const char* name;
  const char* unit;
  double zero_resolution;
};
const std::vector<RepeatabilityFeature>& repeatability_features();

// One feature over the repeats: n values used (missing ones skipped), their
// mean, sample sd, CV = sd / |mean| and the 95 % t-interval of the mean
// (t_{0.975, n-1} sd / sqrt(n)). sd and interval need n >= 2; CV is empty
// too when |mean| < zero_resolution.
struct FeatureSpread {
  std::string feature;
  long n = 0;
  std::optional<double> mean, sd, cv, ci_low, ci_high;
};
FeatureSpread feature_spread(const std::string& feature,
                             const std::vector<double>& values,
                             double zero_resolution);

// The repeats of one commanded (theta, alpha, P_l).
struct CommandRepeatability {
  double theta_deg = 0, alpha_deg = 0, distance_mm = 0;
  long pushes = 0;                    // rows of the table with this command
  std::vector<size_t> rows;           // their indices in the table
  std::vector<FeatureSpread> spread;  // repeatability_features() order
};

// Every command of the table, in the order of its first push.
std::vector<CommandRepeatability> compute_repeatability(const PushTable& table);

// One line per command: which features repeat within which CV (5, 10,
// 25 %), which do not, which stay at ~0; or that it has a single push.
std::string repeatability_verdict(const CommandRepeatability& command);

}  // namespace pushlab
