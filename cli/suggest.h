#pragma once

// Shared by the files of `pushlab suggest` (docs/cli.md): what its outputs
// and figure need besides the search itself.

#include <string>

#include "pushlab/rewards/direction_lattice.h"
#include "pushlab/rewards/direction_search.h"
#include "pushlab/rewards/reward_map.h"

namespace pushlab {

struct SuggestContext {
  std::string session;        // the table's session(s), for titles
  std::string settings_text;  // "yaw thesis settings: pK' = ..."
  RewardKind reward = RewardKind::kCombined;
  RewardSettings settings;
  SearchSettings search;
  std::array<LatticeAxis, 3> axes;     // theta, alpha, P_l
  std::array<std::string, 3> sources;  // "table" or "option", per axis
  long pushes = 0, used = 0;           // rows of the table, with the reward
  SearchObservations observations;
};

// suggest.csv: rank,theta_deg,alpha_deg,distance_mm,mean,sd,acquisition,pushes.
std::string suggest_csv(const DirectionSearch& search,
                        const DirectionLattice& lattice);
// surrogate.csv: every lattice cell: theta_deg,alpha_deg,distance_mm,pushes,
// observed_mean,mean,sd,acquisition.
std::string surrogate_csv(const DirectionSearch& search,
                          const DirectionLattice& lattice,
                          const SuggestContext& context);
// suggest.json (docs/cli.md).
std::string suggest_json(const DirectionSearch& search,
                         const DirectionLattice& lattice,
                         const SuggestContext& context);
// suggest.png: the posterior mean and sd over (theta, alpha) at the
// believed best's P_l, the pushes done and the suggestions marked.
void plot_suggest(const std::string& png_path, const DirectionSearch& search,
                  const DirectionLattice& lattice,
                  const SuggestContext& context);

}  // namespace pushlab
