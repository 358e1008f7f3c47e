# A program of one's own that uses pushlab's libraries (docs/library.md):
#   cmake -S docs/example -B build-example -DCMAKE_PREFIX_PATH=<pushlab prefix>
cmake_minimum_required(VERSION 3.25)
project(pushlab_example LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(pushlab 0.1 REQUIRED)

add_executable(best_direction best_direction.cc)
target_link_libraries(best_direction PRIVATE pushlab::rewards pushlab::io)
