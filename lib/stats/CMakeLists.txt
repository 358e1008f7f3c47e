# General statistics shared by the analysis stages (reward-map, fit).
add_library(pushlab_stats
  correlation.cc
  linear_regression.cc
  student_t.cc
  summary.cc
)
target_include_directories(pushlab_stats PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(pushlab_stats PUBLIC Eigen3::Eigen)
