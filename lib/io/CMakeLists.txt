pushlab_library(io
  bag_frames.cc
  bag_reader.cc
  bag_scan.cc
  bag_streams.cc
  bag_writer.cc
  biotac_column_hints.cc
  biotac_columns.cc
  biotac_csv_reader.cc
  biotac_reader.cc
  biotac_rows.cc
  biotac_timeline.cc
  camera_reader.cc
  camera_writer.cc
  child_process.cc
  csv_reader.cc
  csv_writer.cc
  extract_series_reader.cc
  finger_table_reader.cc
  frame_numbering.cc
  dir_lock.cc
  input_error.cc
  luma_decoder.cc
  output_apart.cc
  output_dir.cc
  progress.cc
  provenance.cc
  push_log_reader.cc
  push_table_reader.cc
  ros_message.cc
  ros_msg_definition.cc
  read_ahead.cc
  session.cc
  session_manifest_reader.cc
  session_manifest_writer.cc
  sha256.cc
  time_text.cc
  video_source.cc
)
target_link_libraries(pushlab_io
  PUBLIC opencv_core opencv_imgcodecs opencv_videoio opencv_imgproc
         nlohmann_json::nlohmann_json fmt::fmt
  PRIVATE yaml-cpp OpenSSL::Crypto PkgConfig::LIBAV)
# rosbag_storage's headers are private to the bag reader and writer: no
# pushlab header includes them.
target_include_directories(pushlab_io SYSTEM PRIVATE
  ${rosbag_storage_INCLUDE_DIRS} ${ROSCORE_INCLUDE_DIRS})
target_link_libraries(pushlab_io PRIVATE
  ${rosbag_storage_LIBRARIES} ${ROSCORE_LINK_LIBRARIES} BZip2::BZip2)
