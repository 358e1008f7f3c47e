add_library(pushlab_report
  plot.cc
)
target_include_directories(pushlab_report PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(pushlab_report PRIVATE PkgConfig::PLPLOT fmt::fmt)
