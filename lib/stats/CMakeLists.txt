# General statistics shared by the analysis stages (reward-map, fit,
# repeatability, robustness).
pushlab_library(stats
  acquisition.cc
  correlation.cc
  gaussian_process.cc
  linear_regression.cc
  local_polynomial.cc
  nelder_mead.cc
  pointwise.cc
  repeatability.cc
  resampling.cc
  reward_draws.cc
  robust.cc
  student_t.cc
  summary.cc
)
target_link_libraries(pushlab_stats PUBLIC pushlab_io Eigen3::Eigen
                                     PRIVATE fmt::fmt)
