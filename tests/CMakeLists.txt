include(GoogleTest)

# One test executable per area; each test names the contract it checks.
function(pushlab_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest_main ${PUSHLAB_TEST_LIBS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  pushlab_target_options(${name} GLUE)
  add_dependencies(${name} pushlab)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 900)
endfunction()

set(PUSHLAB_TEST_LIBS pushlab_io pushlab_synth pushlab_track pushlab_haptic pushlab_features
    pushlab_report apriltag::apriltag
    opencv_calib3d opencv_videoio Eigen3::Eigen)

# Each area keeps its list of tests in its own file.
include(io_tests.cmake)
include(synth_tests.cmake)
include(render_tests.cmake)
include(features_tests.cmake)
include(track_tests.cmake)
include(unit_track_tests.cmake)
include(rewards_tests.cmake)
include(models_tests.cmake)
include(batch_tests.cmake)
include(learn_tests.cmake)
