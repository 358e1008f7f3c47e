// The best push direction of a push table, by the thesis's combined reward
// (docs/methods.md section 2), from a program of one's own: what
// `pushlab reward-map` computes, without its files and figures.
//
//   best_direction PUSHES.csv [yaw|pitch]

#include <cstdio>
#include <exception>
#include <string>

#include "pushlab/io/input_error.h"
#include "pushlab/io/push_table_reader.h"
#include "pushlab/rewards/reward_map.h"
#include "pushlab/rewards/reward_settings.h"

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3) {
    std::fprintf(stderr, "usage: best_direction PUSHES.csv [yaw|pitch]\n");
    return 2;
  }
  try {
    const pushlab::PushTable table = pushlab::read_push_table(argv[1]);
    const pushlab::RewardSettings settings =
        pushlab::thesis_reward_settings(argc == 3 ? argv[2] : "yaw");
    for (double distance : pushlab::push_distances(table.rows)) {
      const pushlab::RewardMap map = pushlab::compute_reward_map(
          pushlab::pushes_at(table.rows, distance), settings, distance);
      const auto kind = pushlab::RewardKind::kCombined;
      const pushlab::RewardOptimum& best = map.optimum[pushlab::index_of(kind)];
      if (!best.grid) {
        std::printf("P_l = %g mm: no push has a combined reward\n", distance);
        continue;
      }
      std::printf(
          "P_l = %g mm: %zu pushes, best (theta, alpha) = (%g, %g) deg,"
          " R_total = %.3f\n",
          distance, map.pushes.size(), best.grid->x, best.grid->y,
          best.grid->value);
    }
    return 0;
  } catch (const pushlab::InputError& e) {
    std::fprintf(stderr, "best_direction: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "best_direction: %s\n", e.what());
    return 1;
  }
}
