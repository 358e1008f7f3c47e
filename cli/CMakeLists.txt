# Glue code: see PUSHLAB_GLUE_OPTIMIZATION in the top CMakeLists.txt.
add_compile_options(${PUSHLAB_GLUE_OPTIMIZATION})

add_executable(pushlab
  main.cc
  batch_command.cc
  batch_discovery.cc
  batch_index_html.cc
  batch_session.cc
  batch_summary.cc
  check_command.cc
  command_table.cc
  extract_command.cc
  extract_plots.cc
  fit_command.cc
  fit_outputs.cc
  fit_plots.cc
  info_command.cc
  learn_command.cc
  learn_outputs.cc
  learn_plots.cc
  model_command.cc
  merge_command.cc
  reward_map_command.cc
  reward_map_outputs.cc
  reward_map_plots.cc
  simulate_command.cc
  simulate_plots.cc
  synth_command.cc
)
target_include_directories(pushlab PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pushlab PRIVATE pushlab_io pushlab_synth pushlab_track
                      pushlab_haptic pushlab_features pushlab_rewards pushlab_models
                      pushlab_learn
                      pushlab_report CLI11::CLI11
                      spdlog::spdlog fmt::fmt TBB::tbb)
