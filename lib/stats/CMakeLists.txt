# General statistics shared by the analysis stages (reward-map, fit).
pushlab_library(stats
  correlation.cc
  linear_regression.cc
  resampling.cc
  student_t.cc
  summary.cc
)
target_link_libraries(pushlab_stats PUBLIC Eigen3::Eigen)
