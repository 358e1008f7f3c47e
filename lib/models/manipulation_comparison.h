#pragma once

// The manipulation comparison of Table 4.2 (section 4.9, docs/methods.md 5):
// the largest rotation a manipulation reaches, the object's position error
// there and the error per degree, for each of the repeated manipulations
// (sequences) of a session and as their mean.

#include <optional>
#include <string>
#include <vector>

#include "pushlab/models/law_fit.h"

namespace pushlab {

// One manipulation (sequence): the push of its largest |delta|.
struct ManipulationMaximum {
  std::string sequence;
  long push_index = 0;                      // index into the input rows
  double max_rotation_deg = 0;              // |delta_deg| there
  std::optional<double> position_error_mm;  // trans_mm there
  std::optional<double> mm_per_deg;         // position error / rotation
};

struct ManipulationComparison {
  std::vector<ManipulationMaximum> manipulations;  // order of first sight
  // params max_rotation_deg, position_error_mm, mm_per_deg: the mean over
  // manipulations, se = sd / sqrt(n) and t_{n-1} 95 % interval (NaN for a
  // single manipulation: one maximum has no spread to measure).
  std::vector<FitParameter> params;
  std::vector<long> n;     // manipulations behind each parameter
  std::vector<double> sd;  // spread over manipulations (NaN if n < 2)
  long left_out = 0;       // pushes without delta_deg
};

// delta_deg and trans_mm per push (NaN = missing), sequence per push (empty
// vector: all one manipulation). Throws std::invalid_argument when no push
// has a rotation.
ManipulationComparison compare_manipulation(
    const std::vector<double>& delta_deg, const std::vector<double>& trans_mm,
    const std::vector<std::string>& sequence);

}  // namespace pushlab
