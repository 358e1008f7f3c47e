cmake_minimum_required(VERSION 3.25)
project(pushlab VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(PUSHLAB_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PUSHLAB_TESTS "Build the GoogleTest suite" ON)

add_compile_options(-Wall -Wextra)
if(PUSHLAB_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  # With the instrumentation GCC 12 reports maybe-uninitialized inside
  # libstdc++'s <regex> (std::function moved in _State): false positives in
  # a system header that the Release build does not show.
  add_compile_options(-Wno-maybe-uninitialized)
  add_link_options(-fsanitize=address,undefined)
endif()

# cli/ and tests/ are glue (options, tables, JSON, assertions) whose compile
# time, not run time, counts: -O3 doubles it against -O2, and under the
# sanitizers -O3 triples it against -Og. lib/, where the time of a run goes,
# keeps -O3 (-O2 under the sanitizers, a third less compile time).
if(PUSHLAB_SANITIZE)
  add_compile_options(-O2)
  set(PUSHLAB_GLUE_OPTIMIZATION -Og)
else()
  set(PUSHLAB_GLUE_OPTIMIZATION -O2)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio calib3d)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(TBB REQUIRED)
find_package(Ceres REQUIRED)
find_package(OpenSSL REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(APRILTAG REQUIRED IMPORTED_TARGET apriltag)
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavcodec libavformat libavutil)
# PLplot's CMake package config is broken on Debian; pkg-config works.
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot-c++)

# Version and source revision go into every provenance.json.
execute_process(COMMAND git rev-parse --short=12 HEAD
                WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE PUSHLAB_GIT_REVISION
                OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT PUSHLAB_GIT_REVISION)
  set(PUSHLAB_GIT_REVISION "unknown")
endif()
configure_file(lib/version.h.in ${CMAKE_BINARY_DIR}/generated/pushlab/version.h)

add_subdirectory(lib/io)
add_subdirectory(lib/track)
add_subdirectory(lib/synth)
add_subdirectory(lib/haptic)
add_subdirectory(lib/features)
add_subdirectory(lib/stats)
add_subdirectory(lib/rewards)
add_subdirectory(lib/models)
add_subdirectory(lib/learn)
add_subdirectory(lib/report)
add_subdirectory(cli)
add_subdirectory(scripts/bench)

if(PUSHLAB_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
