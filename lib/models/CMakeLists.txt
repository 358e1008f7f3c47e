# The laws of chapters 3 and 4 fitted with honest uncertainty (issue 5):
# straight-line laws and linear maps by least squares, the direction law
# with Ceres, the manipulation comparison, and the analytic
# push-and-support models of chapter 3 (pushlab model); law_fits.cc fits
# them to a pushes.csv (pushlab fit), so the io tables are public.
pushlab_library(models
  bootstrap.cc
  direction_fit.cc
  law_fits.cc
  linear_law.cc
  manipulation_comparison.cc
  push_support_model.cc
  push_support_model_reader.cc
)
target_link_libraries(pushlab_models
  PUBLIC pushlab_io pushlab_stats Eigen3::Eigen
  PRIVATE Ceres::ceres yaml-cpp)
