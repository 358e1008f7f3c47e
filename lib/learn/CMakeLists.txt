# Chapter 5 (issue 7): the RBFN manipulation simulator trained on a density
# push table, the episode environment of Eq. 5.36 and the two policy-gradient
# learners (episodic REINFORCE, episodic natural actor-critic).
pushlab_library(learn
  enac.cc
  exploration.cc
  kmeans.cc
  learning_curve.cc
  policy_gradient.cc
  push_environment.cc
  rbfn.cc
  reinforce.cc
  simulator.cc
  simulator_json.cc
)
target_link_libraries(pushlab_learn
  PUBLIC pushlab_io pushlab_rewards pushlab_stats Eigen3::Eigen
  PRIVATE nlohmann_json::nlohmann_json fmt::fmt)
