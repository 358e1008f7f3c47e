#pragma once

// Shared by the files of `pushlab learn` (docs/cli.md, docs/methods.md 6).

#include <string>
#include <vector>

#include "pushlab/learn/learning_curve.h"
#include "pushlab/learn/reinforce.h"

namespace pushlab {

// One algorithm x reward combination and its runs.
struct LearnCell {
  std::string algo;     // "reinforce" or "enac"
  std::string rewards;  // "visual" or "visual-haptic"
  std::vector<LearningRun> runs;
  // Per run, "episodes to 95 % of the plateau" of the episode reward the
  // learner optimises ("reward") and of its visual part ("visual").
  std::vector<PlateauResult> reward_plateau, visual_plateau;
};

// curves.csv: run,episode,reward,baseline,visual_reward,max_param (run
// 0-based, episode 1-based); with several cells algo,rewards come first.
std::string curves_csv(const std::vector<LearnCell>& cells);
// paths.csv: run,step,x_mm,y_mm,z_mm (with several cells algo,rewards
// first): the final policy's mean path from x_0 = 0.
std::string paths_csv(const std::vector<LearnCell>& cells);
// summary.csv: algo,rewards,measure,run,initial,plateau,threshold,
// episodes_to_plateau,runs,sd,ci_low,ci_high: a row per run, then a row
// with empty run holding the means and the 95 % t-interval of
// episodes_to_plateau over the runs that reached it.
std::string summary_csv(const std::vector<LearnCell>& cells);

// Mean, sd and 95 % t-interval of the runs' episodes to plateau.
struct EpisodesSummary {
  long n = 0;
  double mean = 0, sd = 0, ci_low = 0, ci_high = 0;
  bool has_interval = false;
};
EpisodesSummary summarize_episodes(const std::vector<PlateauResult>& runs);

// Figures.
void plot_learning_curves(const std::string& png_path, const LearnCell& cell,
                          const std::string& context);
void plot_traces(const std::string& png_path, const LearnCell& cell,
                 const std::string& context);
void plot_paths(const std::string& png_path, const LearnCell& cell,
                const std::string& context);
void plot_learning_speed(const std::string& png_path,
                         const std::vector<LearnCell>& cells,
                         const std::string& context);

}  // namespace pushlab
