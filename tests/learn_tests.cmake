# lib/learn and pushlab simulate / learn (issue 7).
pushlab_test(learn_test learn_test.cc)
target_link_libraries(learn_test PRIVATE pushlab_learn nlohmann_json::nlohmann_json)
