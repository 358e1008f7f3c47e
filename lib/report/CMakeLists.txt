add_library(pushlab_report
  color_map.cc
  plot.cc
  plot3d.cc
  plot_raster.cc
  scatter_matrix.cc
  surface.cc
)
target_include_directories(pushlab_report PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(pushlab_report
  PRIVATE PkgConfig::PLPLOT fmt::fmt pushlab_stats Eigen3::Eigen
          opencv_imgcodecs opencv_imgproc)
