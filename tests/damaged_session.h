#pragma once

// The damaged-recordings catalogue's helpers (damaged_*_test.cc): copies of
// one short generated session to damage, and the commands run on them.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "test_support.h"

namespace pushlab::test {

// 2 pushes (t_start 2 and 7 s) of 14 s at 15 fps, 320x240.
inline const char kShortSession[] =
    "multi-distance --pushes 2 --duration-scale 0.5 --fps 15 "
    "--resolution 320x240 --seed 1";
constexpr long kShortFrames = 210;

// The generated session with `video` (mp4, avi, frames), shared.
inline std::filesystem::path short_session(const std::string& video) {
  return generated_session("damaged-" + video,
                           std::string(kShortSession) + " --video " + video);
}

// A fresh copy of short_session(video) to damage, at .../damaged-NAME/session.
inline std::filesystem::path session_copy(const std::string& name,
                                          const std::string& video = "mp4") {
  const std::filesystem::path dir = fresh_dir("damaged-" + name) / "session";
  std::filesystem::copy(short_session(video), dir,
                        std::filesystem::copy_options::recursive);
  return dir;
}

inline RunResult info(const std::filesystem::path& dir) {
  return run(pushlab() + " info " + q(dir));
}

// extract DIR -o DIR/../out (-j 2: the machine's cores).
inline RunResult extract(const std::filesystem::path& dir) {
  return run(pushlab() + " extract -j 2 " + q(dir) + " -o " +
             q(dir.parent_path() / "out"));
}

inline void expect_has(const RunResult& r, const std::string& text) {
  EXPECT_NE(r.output.find(text), std::string::npos)
      << "output: " << r.output << "\nexpected: " << text;
}

}  // namespace pushlab::test
