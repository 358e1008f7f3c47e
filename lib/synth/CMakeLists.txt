pushlab_library(synth
  biotac_log_writer.cc
  biotac_model.cc
  h264_writer.cc
  motion_model.cc
  protocol.cc
  ros_messages.cc
  session_bag.cc
  session_generator.cc
  table_only.cc
  tag_renderer.cc
  timeline.cc
  truth_features.cc
)
target_link_libraries(pushlab_synth
  PUBLIC pushlab_io Eigen3::Eigen opencv_core opencv_imgproc
  PRIVATE pushlab_tag PkgConfig::LIBAV opencv_calib3d opencv_videoio TBB::tbb spdlog::spdlog)
