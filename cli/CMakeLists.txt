add_executable(pushlab
  main.cc
  batch_command.cc
  batch_discovery.cc
  batch_groups.cc
  batch_plan.cc
  batch_index_html.cc
  batch_session.cc
  batch_summary.cc
  check_command.cc
  covariance_command.cc
  command_inputs.cc
  command_table.cc
  explore_command.cc
  explore_outputs.cc
  explore_plots.cc
  extract_command.cc
  extract_plots.cc
  fit_command.cc
  fit_equations.cc
  fit_outputs.cc
  fit_plots.cc
  bag_info.cc
  import_command.cc
  info_command.cc
  lattice_option.cc
  learn_command.cc
  learn_outputs.cc
  learn_plots.cc
  model_command.cc
  merge_command.cc
  repeatability_command.cc
  repeatability_plots.cc
  reward_map_command.cc
  reward_options.cc
  search_options.cc
  reward_map_outputs.cc
  reward_map_plots.cc
  robustness_command.cc
  robustness_plots.cc
  simulate_command.cc
  suggest_command.cc
  suggest_outputs.cc
  suggest_plots.cc
  simulate_plots.cc
  synth_command.cc
  usage_error.cc
  vector_option.cc
)
target_include_directories(pushlab PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
pushlab_target_options(pushlab GLUE)
target_link_libraries(pushlab PRIVATE
  pushlab::io pushlab::synth pushlab::track pushlab::haptic pushlab::features
  pushlab::rewards pushlab::models pushlab::learn pushlab::report
  CLI11::CLI11 spdlog::spdlog fmt::fmt TBB::tbb)
install(TARGETS pushlab RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
