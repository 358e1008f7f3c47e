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
# Only the readers of user data and their libFuzzer targets (tests/fuzz),
# instrumented for coverage, ASan and UBSan: scripts/fuzz, with clang.
option(PUSHLAB_FUZZ "Build the libFuzzer targets of tests/fuzz (clang)" OFF)

include(GNUInstallDirs)
include(cmake/pushlab_targets.cmake)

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
find_package(apriltag REQUIRED CONFIG)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavcodec libavformat libavutil)
# PLplot's CMake package config is broken on Debian; pkg-config works.
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot-c++)
# ROS bags: Debian's rosbag_storage (catkin config; its CMake needs Debian's
# python, not a pyenv one first on PATH) and the ROS core it builds on.
if(EXISTS /usr/bin/python3 AND NOT Python3_EXECUTABLE)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "python for the ROS configs")
endif()
find_package(rosbag_storage REQUIRED)
pkg_check_modules(ROSCORE REQUIRED rostime roscpp_serialization cpp_common)
find_package(BZip2 REQUIRED)

# Version and source revision go into every provenance.json.
execute_process(COMMAND git rev-parse --short=12 HEAD
                WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE PUSHLAB_GIT_REVISION
                OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT PUSHLAB_GIT_REVISION)
  set(PUSHLAB_GIT_REVISION "unknown")
endif()
configure_file(lib/version.h.in ${PROJECT_BINARY_DIR}/generated/pushlab/version.h)

# Headers are included as "pushlab/STAGE/file.h": in the build tree through
# this link to lib/, once installed from include/pushlab/.
set(PUSHLAB_INCLUDE_DIR ${PROJECT_BINARY_DIR}/include)
file(MAKE_DIRECTORY ${PUSHLAB_INCLUDE_DIR})
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/lib ${PUSHLAB_INCLUDE_DIR}/pushlab SYMBOLIC)
install(FILES ${PROJECT_BINARY_DIR}/generated/pushlab/version.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/pushlab)

if(PUSHLAB_FUZZ)
  # The readers and their fuzz targets, nothing else (tests/fuzz).
  add_subdirectory(tests/fuzz)
  return()
endif()
add_subdirectory(lib/io)
add_subdirectory(lib/tag)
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

# find_package(pushlab) for programs of one's own (docs/library.md).
include(CMakePackageConfigHelpers)
install(EXPORT pushlabTargets NAMESPACE pushlab::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pushlab)
configure_package_config_file(cmake/pushlabConfig.cmake.in
  ${PROJECT_BINARY_DIR}/pushlabConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pushlab)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/pushlabConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/pushlabConfig.cmake
              ${PROJECT_BINARY_DIR}/pushlabConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pushlab)

if(PUSHLAB_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
