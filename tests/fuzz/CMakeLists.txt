# libFuzzer executables (PUSHLAB_FUZZ=ON, clang with libclang-rt): one per
# reader of user data, <name>_fuzz, run by scripts/fuzz.
#
# They link one library of only the lib/ sources the readers use (and what
# those call), not the whole stages: the stages' other sources (fits,
# learners, searches) would double the build, which CI pays on each run.
# pushlab_target_options instruments it for coverage and ASan+UBSan.
include(targets.cmake)
set(reader_sources
  io/bag_frames.cc io/bag_reader.cc io/bag_scan.cc io/bag_streams.cc
  io/biotac_column_hints.cc io/biotac_columns.cc io/biotac_csv_reader.cc
  io/biotac_reader.cc io/biotac_rows.cc io/biotac_timeline.cc
  io/camera_reader.cc io/csv_reader.cc io/frame_numbering.cc
  io/input_error.cc io/luma_decoder.cc io/push_log_reader.cc
  io/push_table_reader.cc io/ros_message.cc io/ros_msg_definition.cc
  io/session_manifest_reader.cc io/sha256.cc io/time_text.cc
  io/video_source.cc
  models/push_support_model.cc models/push_support_model_reader.cc
  learn/kmeans.cc learn/rbfn.cc learn/simulator.cc learn/simulator_json.cc
  rewards/feature_reward.cc rewards/push_rewards.cc
  rewards/reward_settings.cc)
list(TRANSFORM reader_sources PREPEND ${PROJECT_SOURCE_DIR}/lib/)
add_library(pushlab_fuzz_readers STATIC ${reader_sources} fuzz_target.cc)
target_include_directories(pushlab_fuzz_readers PUBLIC
  ${PUSHLAB_INCLUDE_DIR} ${PROJECT_BINARY_DIR}/generated)
target_include_directories(pushlab_fuzz_readers SYSTEM PRIVATE
  ${rosbag_storage_INCLUDE_DIRS} ${ROSCORE_INCLUDE_DIRS})
target_link_libraries(pushlab_fuzz_readers
  PUBLIC opencv_core opencv_imgcodecs opencv_videoio opencv_imgproc
         Eigen3::Eigen nlohmann_json::nlohmann_json fmt::fmt
  PRIVATE yaml-cpp OpenSSL::Crypto PkgConfig::LIBAV ${rosbag_storage_LIBRARIES}
          ${ROSCORE_LINK_LIBRARIES} BZip2::BZip2)
pushlab_target_options(pushlab_fuzz_readers LIB)
foreach(name ${PUSHLAB_FUZZ_TARGETS})
  add_executable(${name}_fuzz ${name}_fuzz.cc)
  target_compile_definitions(${name}_fuzz PRIVATE PUSHLAB_LIBFUZZER)
  target_link_libraries(${name}_fuzz PRIVATE pushlab_fuzz_readers)
  pushlab_target_options(${name}_fuzz GLUE)
  target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
endforeach()
