include(GoogleTest)

# One test executable per area; each test names the contract it checks.
#
# Every test has one ctest label, its tier (scripts/test --quick runs `unit`):
#   unit      one piece against hand-computed or closed-form values, or a
#             command on tables and small hand-made files: seconds
#   sessions  generates or extracts video sessions
#   slow      sweeps over every experiment type, and session tests whose
#             code another test runs under the sanitizers: the Release pass
#             only
# pushlab_test(NAME SOURCES... [LABEL tier] [UNIT f] [SESSIONS f] [SLOW f])
# LABEL (default unit) is the tier of the tests no filter names; UNIT,
# SESSIONS and SLOW are gtest filters ("A.*:B.c-A.d") naming the tests of
# that tier, disjoint from each other.
function(pushlab_test name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "LABEL;UNIT;SESSIONS;SLOW" "")
  add_executable(${name} ${arg_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE GTest::gtest_main ${PUSHLAB_TEST_LIBS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  pushlab_target_options(${name} GLUE)
  add_dependencies(${name} pushlab)
  if(NOT arg_LABEL)
    set(arg_LABEL unit)
  endif()
  set(named "")
  foreach(tier UNIT SESSIONS SLOW)
    if(arg_${tier})
      string(TOLOWER ${tier} label)
      gtest_discover_tests(${name} TEST_FILTER "${arg_${tier}}"
                           DISCOVERY_TIMEOUT 60
                           PROPERTIES TIMEOUT 900 LABELS ${label})
      string(REGEX REPLACE "-.*" "" positive "${arg_${tier}}")
      list(APPEND named ${positive})
    endif()
  endforeach()
  set(rest "*")
  if(named)
    list(JOIN named ":" rest)
    set(rest "-${rest}")
  endif()
  gtest_discover_tests(${name} TEST_FILTER "${rest}" DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 900 LABELS ${arg_LABEL})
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
include(tag_tests.cmake)
include(unit_track_tests.cmake)
include(rewards_tests.cmake)
include(models_tests.cmake)
include(batch_tests.cmake)
include(learn_tests.cmake)
include(analyses_tests.cmake)
include(fuzz_tests.cmake)
