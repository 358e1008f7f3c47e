# lib/rewards, lib/stats and pushlab reward-map (issue 4).
pushlab_test(rewards_test rewards_test.cc)
target_link_libraries(rewards_test PRIVATE pushlab_rewards pushlab_stats)
pushlab_test(reward_map_test reward_map_test.cc SESSIONS "RewardMapSessions.*")
pushlab_test(covariance_command_test covariance_command_test.cc)
# lib/stats/gaussian_process, acquisition and lib/rewards/direction_search
# (issue 20).
pushlab_test(search_test search_test.cc)
target_link_libraries(search_test PRIVATE pushlab_rewards pushlab_stats)
# The features surrogate: lib/stats/reward_draws, lib/rewards/feature_reward.
pushlab_test(feature_search_test feature_search_test.cc)
target_link_libraries(feature_search_test PRIVATE pushlab_rewards pushlab_stats)
