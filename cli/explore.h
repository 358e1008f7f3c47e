#pragma once

// Shared by the files of `pushlab explore` (docs/cli.md).

#include <array>
#include <string>
#include <vector>

#include "pushlab/learn/exploration.h"

namespace pushlab {

// Every campaign of one strategy, and its summary.
struct StrategyResult {
  ExploreStrategy strategy = ExploreStrategy::kGrid;
  std::vector<Campaign> campaigns;  // by run
  FoundSummary found;
};

struct ExploreContext {
  std::string simulator;      // file name, for titles
  std::string settings_text;  // "yaw thesis settings: ..."
  ExploreSettings settings;
  ExploreTruth truth;
  int budget = 0;
  // Per network: "repeats" or "residual" (docs/methods.md 10).
  std::array<std::string, 4> noise_source;
};

// campaigns.csv: strategy,run,found_at,final_theta_deg,final_alpha_deg,
// final_regret.
std::string campaigns_csv(const std::vector<StrategyResult>& results,
                          const ExploreContext& context);
// regret.csv: strategy,pushes,regret_median,regret_p2_5,regret_p97_5,
// regret_mean,within_one_cell.
std::string regret_csv(const std::vector<StrategyResult>& results);
// summary.csv: strategy,runs,found,median_pushes,ci_low,ci_high,budget,cells.
std::string summary_csv(const std::vector<StrategyResult>& results,
                        const ExploreContext& context);
// truth.csv: theta_deg,alpha_deg,distance_mm,r_total,r_h (expected per
// push), r_total_noise_free,r_h_noise_free.
std::string truth_csv(const ExploreContext& context);
// explore.json: the truth's best cells, the settings and the summary.
std::string explore_json(const std::vector<StrategyResult>& results,
                         const ExploreContext& context);

// pushes_to_find.png and regret.png.
void plot_pushes_to_find(const std::string& png_path,
                         const std::vector<StrategyResult>& results,
                         const ExploreContext& context);
void plot_regret(const std::string& png_path,
                 const std::vector<StrategyResult>& results,
                 const ExploreContext& context);

}  // namespace pushlab
