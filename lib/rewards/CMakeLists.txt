# Rewards over push directions (docs/methods.md section 2): per-push R_H, R_V,
# R_total, the (theta, alpha) grid of cell means, maxima, the sub-grid
# optimum and the pK' sensitivity family.
pushlab_library(rewards
  direction_lattice.cc
  direction_search.cc
  feature_reward.cc
  grid_maxima.cc
  push_rewards.cc
  reward_map.cc
  reward_settings.cc
  sensitivity.cc
  subgrid_bootstrap.cc
  subgrid_fit.cc
)
target_link_libraries(pushlab_rewards
  PUBLIC pushlab_io pushlab_stats Eigen3::Eigen
  PRIVATE TBB::tbb)
