pushlab_library(report
  color_map.cc
  plot.cc
  plot3d.cc
  plot_raster.cc
  scatter_matrix.cc
  surface.cc
  time_axis.cc
)
target_link_libraries(pushlab_report
  PRIVATE PkgConfig::PLPLOT fmt::fmt pushlab_stats Eigen3::Eigen
          opencv_imgcodecs opencv_imgproc)
