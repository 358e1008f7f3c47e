#pragma once

#include <optional>
#include <vector>

namespace pushlab {

// How "episodes to 95 % of the plateau" is read off a learning curve:
//  * s_j: centred moving average of the episode reward over W =
//    max(1, round(smooth_fraction x episodes)) episodes (truncated at the
//    ends);
//  * plateau P: mean raw reward over the last tail_fraction of episodes;
//  * initial I: mean raw reward over the first W episodes;
//  * episodes to plateau: the first episode j (1-based) with
//    s_j >= I + level (P - I) -- 95 % of the rise, so that the offset of a
//    reward (the negative haptic term) does not matter; missing when P <= I
//    (nothing learned).
struct PlateauSettings {
  double smooth_fraction = 0.05;
  double tail_fraction = 0.1;
  double level = 0.95;
};

struct PlateauResult {
  double initial = 0, plateau = 0, threshold = 0;
  std::optional<long> episodes;
};

std::vector<double> centred_moving_average(const std::vector<double>& values,
                                           int window);
int smoothing_window(size_t episodes, const PlateauSettings& settings);
PlateauResult episodes_to_plateau(const std::vector<double>& curve,
                                  const PlateauSettings& settings = {});

}  // namespace pushlab
