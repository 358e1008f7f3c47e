add_executable(pushlab
  main.cc
  command_table.cc
  info_command.cc
  synth_command.cc
)
target_include_directories(pushlab PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pushlab PRIVATE pushlab_io pushlab_synth CLI11::CLI11
                      spdlog::spdlog fmt::fmt TBB::tbb)
