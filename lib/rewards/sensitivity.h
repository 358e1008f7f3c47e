#pragma once

#include <optional>
#include <string>
#include <vector>

#include "pushlab/rewards/reward_map.h"

namespace pushlab {

// One expected haptic feature pK' of the sensitivity family.
struct PkRefMember {
  std::string name;         // file-name safe, e.g. "pk1_plus25"
  std::string description;  // for figures and stdout
  Vec3 pk_ref{};
};

// The family around `base` (Figs. 4.18, 4.23: "the local maximum ... is not
// sensitive to the chosen parameters"): the base itself, each element
// +-25 % (an element that is 0 moves by +-25 % of its weight w_i, the scale
// R_H measures it in), and the alternative the thesis names for choosing
// pK': its first element set to the experiment's mean pk1 (section 4.5, "it
// is set as the average value of pk1 in experiments"), when that is known.
std::vector<PkRefMember> pk_ref_family(const RewardSettings& base,
                                       std::optional<double> mean_pk1);

struct SensitivityResult {
  PkRefMember member;
  RewardMap map;
  // Whether the best cell of R_H / R_total differs from the base map's.
  bool haptic_moved = false;
  bool combined_moved = false;
  // How far the best R_total cell moved, in grid steps (the larger of the
  // theta and alpha index differences; 0 = the same cell).
  long combined_shift = 0;
  // Whether R_H has a local maximum within one grid step of the base map's
  // best combined cell: the thesis's robustness criterion ("at least a bump
  // is located around position (90, -30) in each sub-figure").
  bool haptic_maximum_near_base_best = false;
};

// Maps for every member over the same pushes as `base` (the first result is
// the base itself).
std::vector<SensitivityResult> pk_ref_sensitivity(const RewardMap& base);

}  // namespace pushlab
