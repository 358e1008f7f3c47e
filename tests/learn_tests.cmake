# lib/learn and pushlab simulate / learn (issue 7).
pushlab_test(learn_test learn_test.cc)
target_link_libraries(learn_test PRIVATE pushlab_learn nlohmann_json::nlohmann_json)
# lib/learn/exploration and pushlab suggest / explore on bad input (issue 20).
pushlab_test(explore_test explore_test.cc)
target_link_libraries(explore_test PRIVATE pushlab_learn)
