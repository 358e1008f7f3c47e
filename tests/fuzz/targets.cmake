# The fuzz targets, tests/fuzz/<name>_fuzz.cc each: the libFuzzer build
# (tests/fuzz/CMakeLists.txt) and the replay test (tests/fuzz_tests.cmake)
# build the same list.
set(PUSHLAB_FUZZ_TARGETS
  session_yaml
  camera_yaml
  biotac_csv
  biotac_mapped
  push_log
  push_table
  model_yaml
  simulator_json
  bag
  video_frame)
# What they read with: lib/io, the model file of lib/models, simulator.json
# of lib/learn.
set(PUSHLAB_FUZZ_LIBS pushlab_io pushlab_models pushlab_learn)
