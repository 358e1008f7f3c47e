pushlab_library(io
  biotac_column_hints.cc
  biotac_columns.cc
  biotac_csv_reader.cc
  biotac_reader.cc
  camera_reader.cc
  camera_writer.cc
  child_process.cc
  csv_reader.cc
  csv_writer.cc
  extract_series_reader.cc
  finger_table_reader.cc
  input_error.cc
  luma_decoder.cc
  output_dir.cc
  progress.cc
  provenance.cc
  push_log_reader.cc
  push_table_reader.cc
  read_ahead.cc
  session.cc
  session_manifest_reader.cc
  session_manifest_writer.cc
  sha256.cc
  video_source.cc
)
target_link_libraries(pushlab_io
  PUBLIC opencv_core opencv_imgcodecs opencv_videoio opencv_imgproc
         nlohmann_json::nlohmann_json fmt::fmt
  PRIVATE yaml-cpp OpenSSL::Crypto PkgConfig::LIBAV)
