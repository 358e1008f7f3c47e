# How every pushlab target is built: warnings, its optimisation level and the
# sanitizers are set per target here, not as global flags.
#
# lib/ is where the time of a run goes and keeps -O3 (-O2 under the
# sanitizers, a third less compile time). cli/, tests/ and the docs example
# are glue (options, tables, JSON, assertions) whose compile time counts:
# -O3 doubles it against -O2, and under the sanitizers -O3 triples it
# against -Og. The levels apply to the Release build type, the project's
# default; other build types keep their own flags.

if(CMAKE_BUILD_TYPE STREQUAL "Release")
  # Release's -O3 would otherwise stand before, and be overridden by, each
  # target's own level.
  string(REPLACE "-O3" "" CMAKE_CXX_FLAGS_RELEASE "${CMAKE_CXX_FLAGS_RELEASE}")
  string(REPLACE "-O3" "" CMAKE_C_FLAGS_RELEASE "${CMAKE_C_FLAGS_RELEASE}")
  if(PUSHLAB_FUZZ)
    # libFuzzer's advice; -O1 also keeps the fuzz build short.
    set(PUSHLAB_LIB_OPTIMIZATION -O1)
    set(PUSHLAB_GLUE_OPTIMIZATION -O1)
  elseif(PUSHLAB_SANITIZE)
    set(PUSHLAB_LIB_OPTIMIZATION -O2)
    set(PUSHLAB_GLUE_OPTIMIZATION -Og)
  else()
    set(PUSHLAB_LIB_OPTIMIZATION -O3)
    set(PUSHLAB_GLUE_OPTIMIZATION -O2)
  endif()
endif()

# pushlab_target_options(TARGET LIB|GLUE)
function(pushlab_target_options target kind)
  target_compile_options(${target} PRIVATE -Wall -Wextra
                         ${PUSHLAB_${kind}_OPTIMIZATION})
  if(PUSHLAB_SANITIZE)
    target_compile_options(${target} PRIVATE
      -fsanitize=address,undefined -fno-omit-frame-pointer
      -fno-sanitize-recover=undefined
      # With the instrumentation GCC 12 reports maybe-uninitialized inside
      # libstdc++'s <regex> (std::function moved in _State): false positives
      # in a system header that the Release build does not show.
      -Wno-maybe-uninitialized)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
  if(PUSHLAB_FUZZ)
    # Coverage feedback for libFuzzer in everything pushlab compiles; the
    # fuzz executables link -fsanitize=fuzzer (tests/fuzz/CMakeLists.txt).
    # Line tables name the source lines of a finding at little build cost.
    target_compile_options(${target} PRIVATE
      -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
      -fno-sanitize-recover=undefined -gline-tables-only)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
endfunction()

# pushlab_library(STAGE SOURCES...): the static library pushlab_STAGE of
# lib/STAGE, also known as pushlab::STAGE, whose headers are included as
# "pushlab/STAGE/....h" and installed with it.
function(pushlab_library stage)
  set(target pushlab_${stage})
  add_library(${target} STATIC ${ARGN})
  add_library(pushlab::${stage} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${stage})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${PUSHLAB_INCLUDE_DIR}>
    $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  pushlab_target_options(${target} LIB)
  install(TARGETS ${target} EXPORT pushlabTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/pushlab/${stage}
          FILES_MATCHING PATTERN "*.h")
endfunction()
