# The fuzz targets' entries without libFuzzer (tests/fuzz): every seed of
# tests/fuzz/corpus and every input a fuzzer crashed on,
# tests/fuzz/regressions, replayed in the regular build.
include(fuzz/targets.cmake)
set(fuzz_sources "")
foreach(name ${PUSHLAB_FUZZ_TARGETS})
  list(APPEND fuzz_sources fuzz/${name}_fuzz.cc)
endforeach()
pushlab_test(fuzz_replay_test fuzz_replay_test.cc fuzz/fuzz_target.cc
             ${fuzz_sources})
target_link_libraries(fuzz_replay_test PRIVATE ${PUSHLAB_FUZZ_LIBS})
